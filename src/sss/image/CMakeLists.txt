sss_add_library(image
  SOURCES canonical.cc canonical_file.cc downsample.cc footprint.cc georeference.cc masks.cc ping_frame.cc
  DEPS sss::core opencv_imgproc)
