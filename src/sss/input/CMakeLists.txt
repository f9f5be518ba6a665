sss_add_library(input
  SOURCES recording.cc survey_source.cc
  DEPS sss::image sss::io sss::jsf sss::xtf fmt::fmt)
