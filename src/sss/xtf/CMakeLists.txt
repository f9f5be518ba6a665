sss_add_library(xtf
  SOURCES xtf_reader.cc xtf_waterfall.cc
  DEPS sss::core opencv_core)
