sss_add_library(eval
  SOURCES closure_error.cc error_stats.cc trajectory_metrics.cc landmark_consistency.cc landmark_depth.cc run_checks.cc
  DEPS sss::image sss::slam fmt::fmt)
