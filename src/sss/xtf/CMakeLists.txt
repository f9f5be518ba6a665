sss_add_library(xtf
  SOURCES bottom_track.cc line_split.cc xtf_reader.cc xtf_survey.cc xtf_waterfall.cc xtf_writer.cc
  DEPS sss::core sss::geo sss::io opencv_core fmt::fmt)
