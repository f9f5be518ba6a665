sss_add_library(core
  SOURCES bathymetry.cc error.cc pose.cc sonar.cc survey.cc
  DEPS Eigen3::Eigen opencv_core)
