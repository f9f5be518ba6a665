sss_add_library(jsf SOURCES jsf_reader.cc DEPS sss::core sss::xtf fmt::fmt)
