sss_add_library(mosaic
  SOURCES mosaic.cc
  DEPS sss::image sss::viz opencv_imgproc)
