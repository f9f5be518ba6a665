sss_add_library(image
  SOURCES canonical.cc downsample.cc georeference.cc masks.cc ping_frame.cc
  DEPS sss::core opencv_imgproc)
