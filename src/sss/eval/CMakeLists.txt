sss_add_library(eval
  SOURCES closure_error.cc error_stats.cc evaluate_run.cc trajectory_metrics.cc landmark_consistency.cc landmark_depth.cc
          run_checks.cc
  DEPS sss::image sss::input sss::io sss::match sss::slam nlohmann_json::nlohmann_json fmt::fmt)
