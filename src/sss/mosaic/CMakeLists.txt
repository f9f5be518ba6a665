sss_add_library(mosaic
  SOURCES mosaic.cc mosaic_files.cc overview.cc
  DEPS sss::geo sss::image sss::io sss::viz opencv_imgproc)
