sss_add_library(xtf
  SOURCES xtf_reader.cc xtf_survey.cc xtf_waterfall.cc
  DEPS sss::core sss::geo opencv_core fmt::fmt)
