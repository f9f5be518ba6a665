sss_add_library(viz
  SOURCES preview.cc
  DEPS sss::core opencv_imgproc)
