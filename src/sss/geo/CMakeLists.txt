sss_add_library(geo
  SOURCES local_frame.cc
  DEPS sss::core Eigen3::Eigen PROJ::proj fmt::fmt)
