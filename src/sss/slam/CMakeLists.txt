find_package(Ceres REQUIRED)
sss_add_library(slam
  SOURCES closure_consistency.cc correction_through_gaps.cc loop_closure.cc loop_closures_csv.cc nadir_depth.cc pose_graph.cc
          pose_covariance.cc position_fixes.cc relative_pose.cc speed_scale_pairs.cc trajectory_error.cc
  DEPS sss::image sss::io Ceres::ceres)
