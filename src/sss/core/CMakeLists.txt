sss_add_library(core
  SOURCES bathymetry.cc error.cc huge_pages.cc lazy_zero.cc mapped_mats.cc parallel.cc pose.cc sonar.cc sonar_geometry.cc statistics.cc survey.cc
  DEPS Eigen3::Eigen opencv_core Threads::Threads)
