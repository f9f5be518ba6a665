# sss::sim
