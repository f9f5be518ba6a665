sss_add_library(eval
  SOURCES error_stats.cc trajectory_metrics.cc landmark_consistency.cc
  DEPS sss::image fmt::fmt)
