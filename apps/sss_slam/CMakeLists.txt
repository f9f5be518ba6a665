# the sss-slam CLI
