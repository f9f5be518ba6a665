sss_add_library(geo
  SOURCES local_frame.cc projected_crs.cc
  DEPS sss::core Eigen3::Eigen PROJ::proj fmt::fmt)
