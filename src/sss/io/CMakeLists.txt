# sss::io — filled in by the survey I/O work
