sss_add_library(xtf
  SOURCES bottom_track.cc line_split.cc xtf_reader.cc xtf_survey.cc xtf_waterfall.cc
  DEPS sss::core sss::geo opencv_core fmt::fmt)
