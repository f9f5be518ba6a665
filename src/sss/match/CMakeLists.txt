sss_add_library(match
  SOURCES evaluate.cc features.cc matcher.cc sift_descriptor.cc survey_matcher.cc
  DEPS sss::image opencv_features2d opencv_imgproc)
