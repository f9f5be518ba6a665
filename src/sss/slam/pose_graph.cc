#include "sss/slam/pose_graph.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "sss/core/parallel.h"
#include "sss/core/pose.h"
#include "sss/slam/costs.h"

namespace sss::slam {
namespace {

struct PoseBlock {
  double t[3] = {0.0, 0.0, 0.0};
  double q[4] = {0.0, 0.0, 0.0, 1.0};  // Eigen order x, y, z, w
};

Eigen::Isometry3d ToIsometry(const PoseBlock& b) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::Quaterniond(b.q[3], b.q[0], b.q[1], b.q[2]).normalized().toRotationMatrix();
  p.translation() = Eigen::Vector3d(b.t[0], b.t[1], b.t[2]);
  return p;
}

PoseBlock FromIsometry(const Eigen::Isometry3d& p) {
  PoseBlock b;
  const Eigen::Quaterniond q(p.linear());
  b.t[0] = p.translation().x(), b.t[1] = p.translation().y(), b.t[2] = p.translation().z();
  b.q[0] = q.x(), b.q[1] = q.y(), b.q[2] = q.z(), b.q[3] = q.w();
  return b;
}

Eigen::Isometry3d BodyPose(const PingNav& p) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = RotationFromRollPitchYaw(p.rpy_rad);
  pose.translation() = p.position_m;
  return pose;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

std::string PoseGraphOptions::Check() const {
  if (!(odometry_translation_fraction > 0.0) || !(min_odometry_translation_sigma_m > 0.0))
    return "odometry_translation_fraction, min_odometry_translation_sigma_m: expected numbers > 0";
  if (!(odometry_roll_pitch_rad_per_sqrt_m > 0.0) || !(odometry_yaw_rad_per_sqrt_m > 0.0))
    return "odometry rotation sigmas: expected numbers > 0";
  if (!(closure_covariance_scale > 0.0)) return "closure_covariance_scale: expected a number > 0";
  if (!(closure_loss_scale >= 0.0)) return "closure_loss_scale: expected a number >= 0 (0 = no robust loss)";
  if (!(prior_sigma_m > 0.0) || !(prior_sigma_rad > 0.0)) return "prior sigmas: expected numbers > 0";
  if (incremental_iterations < 1 || final_iterations < 1) return "iterations: expected integers >= 1";
  if (!(key_pose_spacing_m >= 0.0) || !std::isfinite(key_pose_spacing_m))
    return "key_pose_spacing_m: expected a number >= 0 (0 = no key poses by spacing)";
  if (!(speed_scale_prior_sigma > 0.0)) return "speed_scale_prior_sigma: expected a number > 0";
  if (!(world_velocity_prior_sigma_mps > 0.0) || !(fixes_world_velocity_prior_sigma_mps > 0.0))
    return "world_velocity_prior_sigma_mps, fixes_world_velocity_prior_sigma_mps: expected numbers > 0";
  if (!(speed_scale_min_significance >= 0.0)) return "speed_scale_min_significance: expected a number >= 0";
  if (const std::string e = speed_scale_pairs.Check(); !e.empty()) return "speed_scale_pairs_" + e;
  if (!(closure_gate_chi2 >= 0.0)) return "closure_gate_chi2: expected a number >= 0 (0 = no test)";
  if (closure_gate_rounds < 0) return "closure_gate_rounds: expected an integer >= 0";
  if (!(pair_gate_max_median_m >= 0.0)) return "pair_gate_max_median_m: expected a number >= 0 (0 = no test)";
  if (pair_gate_rounds < 0) return "pair_gate_rounds: expected an integer >= 0";
  if (!(closure_gate_min_sigma_m >= 0.0) || !(closure_gate_min_sigma_rad >= 0.0))
    return "closure_gate_min_sigma_m, closure_gate_min_sigma_rad: expected numbers >= 0";
  if (!(max_fix_gap_s > 0.0)) return "max_fix_gap_s: expected a number > 0";
  if (!(fix_loss_scale >= 0.0)) return "fix_loss_scale: expected a number >= 0 (0 = no robust loss)";
  if (!(fix_gate_chi2 >= 0.0)) return "fix_gate_chi2: expected a number >= 0 (0 = no test)";
  if (fix_gate_rounds < 0) return "fix_gate_rounds: expected an integer >= 0";
  if (!(heading_sigma_rad > 0.0) || !(heading_correlation_m > 0.0) || !(heading_bias_prior_sigma_rad > 0.0))
    return "heading_sigma_rad, heading_correlation_m, heading_bias_prior_sigma_rad: expected numbers > 0";
  return "";
}

std::string DescribeSpeedScale(const PoseGraphReport& r) {
  const SpeedScaleFromPairs& p = r.speed_scale_pairs;
  const double k = 100.0 * r.speed_scale_error, sigma = 100.0 * r.speed_scale_sigma;
  if (r.speed_scale_tested_by_pairs && !p.significant)
    return fmt::format("no DR speed-scale error found ({} consecutive swath pairs: mean {:+.3f} %, t = {:.1f})",
                       p.pairs.size(), 100.0 * p.mean, p.t);
  if (r.speed_scale_used && r.speed_scale_tested_by_pairs)
    return fmt::format("DR speed-scale error {:+.3f} % +- {:.3f} % ({} consecutive swath pairs: mean {:+.3f} %, t = {:.1f})",
                       k, sigma, p.pairs.size(), 100.0 * p.mean, p.t);
  if (r.speed_scale_used) return fmt::format("DR speed-scale error {:+.3f} % +- {:.3f} %", k, sigma);
  if (sigma > 0.0)
    return fmt::format("DR speed-scale error {:+.3f} % +- {:.3f} %, not significant: the DR's scale kept", k, sigma);
  return "";
}

std::vector<Trajectory> OptimizePoseGraph(const std::vector<Trajectory>& dr, const std::vector<LoopClosure>& closures,
                                          const PoseGraphOptions& o, PoseGraphReport* report) {
  return OptimizePoseGraph(dr, closures, {}, o, report);
}

std::vector<Trajectory> OptimizePoseGraph(const std::vector<Trajectory>& dr, const std::vector<LoopClosure>& closures,
                                          const std::vector<PositionFix>& fixes, const PoseGraphOptions& o,
                                          PoseGraphReport* report) {
  PoseGraphReport r;
  // One block per ping, in survey order; index of a swath's first ping.
  std::vector<int> first(dr.size() + 1, 0);
  for (size_t s = 0; s < dr.size(); ++s) first[s + 1] = first[s] + static_cast<int>(dr[s].size());
  const int n = first.back();
  std::vector<Eigen::Isometry3d> dr_pose(n);
  std::vector<double> time_s(n);
  for (size_t s = 0; s < dr.size(); ++s)
    for (size_t p = 0; p < dr[s].size(); ++p) {
      dr_pose[first[s] + p] = BodyPose(dr[s][p]);
      time_s[first[s] + p] = dr[s][p].time_s;
    }
  r.pings = n;
  const Eigen::Vector2d not_placed = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  r.fix_residual_m.assign(fixes.size(), not_placed);
  r.fix_residual_dr_m.assign(fixes.size(), not_placed);
  r.fix_outcomes.assign(fixes.size(), FixOutcome::kOutsideSpan);
  if (n == 0) {
    if (report) *report = r;
    return dr;
  }

  // The fixes in the graph, and the DR aligned to them as the starting point.
  std::vector<const PingNav*> pings;
  for (const Trajectory& t : dr)
    for (const PingNav& p : t) pings.push_back(&p);
  const std::vector<FixPlacement> placement = PlaceFixes(dr, fixes, o.max_fix_gap_s);
  std::vector<int> placed;  // indices into `fixes`
  for (size_t k = 0; k < fixes.size(); ++k) {
    r.fix_outcomes[k] = n < 2 ? FixOutcome::kOutsideSpan : placement[k].outcome;  // one ping spans no time
    if (r.fix_outcomes[k] != FixOutcome::kUsed) continue;
    placed.push_back(static_cast<int>(k));
    r.fix_residual_dr_m[k] = PositionAt(pings, placement[k]) - fixes[k].position_m;
  }
  const bool with_fixes = !placed.empty();

  // The key poses (graph poses): ping indices in survey order; per ping, its key pose's index
  // (the nearest one in its swath) and whether it is one.
  std::vector<bool> forced(n, false);
  for (const int k : placed) forced[placement[k].ping] = forced[std::min(placement[k].ping + 1, n - 1)] = true;
  auto valid = [&](const LoopClosure& c) {  // pings inside their swaths, two different swaths
    if (c.swath_a < 0 || c.swath_b < 0 || c.swath_a >= static_cast<int>(dr.size()) ||
        c.swath_b >= static_cast<int>(dr.size()) || c.swath_a == c.swath_b)
      return false;
    return c.ping_a >= 0 && c.ping_a < static_cast<int>(dr[c.swath_a].size()) && c.ping_b >= 0 &&
           c.ping_b < static_cast<int>(dr[c.swath_b].size());
  };
  if (o.key_poses_at_constraints)
    for (const LoopClosure& c : closures)
      if (valid(c)) forced[first[c.swath_a] + c.ping_a] = forced[first[c.swath_b] + c.ping_b] = true;
  // With neither, every ping is a graph pose.
  const bool every_ping = !o.key_poses_at_constraints && o.key_pose_spacing_m <= 0.0;
  std::vector<int> keys, key_of(n, -1), key_index(n, -1);
  std::vector<int> first_key(dr.size() + 1, 0);
  for (size_t s = 0; s < dr.size(); ++s) {
    first_key[s] = static_cast<int>(keys.size());
    double travelled = 0.0;
    for (int i = first[s]; i < first[s + 1]; ++i) {
      if (i > first[s]) travelled += (dr_pose[i].translation() - dr_pose[i - 1].translation()).norm();
      if (i == first[s] || i + 1 == first[s + 1] || forced[i] || every_ping ||
          (o.key_pose_spacing_m > 0.0 && travelled >= o.key_pose_spacing_m)) {
        key_index[i] = static_cast<int>(keys.size());
        keys.push_back(i);
        travelled = 0.0;
      }
    }
  }
  first_key[dr.size()] = static_cast<int>(keys.size());
  for (size_t s = 0; s < dr.size(); ++s)
    for (int k = first_key[s]; k < first_key[s + 1]; ++k) {
      const int from = k == first_key[s] ? first[s] : (keys[k - 1] + keys[k]) / 2 + 1;
      const int to = k + 1 == first_key[s + 1] ? first[s + 1] : (keys[k] + keys[k + 1]) / 2 + 1;
      for (int i = from; i < to; ++i) key_of[i] = k;
    }
  const int m = static_cast<int>(keys.size());
  std::vector<PoseBlock> blocks(m);  // per key pose
  r.poses = m;
  if (o.estimate_speed_scale && o.speed_scale_from_pairs) {  // (it skips invalid closures itself)
    r.speed_scale_pairs = EstimateSpeedScaleFromPairs(dr, closures, o.speed_scale_pairs);
    r.speed_scale_tested_by_pairs = !with_fixes || !o.calibrate_speed_scale_with_fixes;
  }
  const bool closures_calibrate =
      o.estimate_speed_scale && (!o.speed_scale_from_pairs || r.speed_scale_pairs.significant);
  const bool calibrate = closures_calibrate || (with_fixes && o.calibrate_speed_scale_with_fixes);
  const bool scale_held = calibrate && !with_fixes && o.speed_scale_from_pairs && o.speed_scale_held_at_pairs;
  const bool estimate_heading = with_fixes && o.estimate_heading_bias;
  Eigen::Isometry3d aligned_from_dr = Eigen::Isometry3d::Identity();
  if (with_fixes) {
    std::vector<Eigen::Vector2d> from;
    std::vector<PositionFix> used;
    for (const int k : placed) from.push_back(PositionAt(pings, placement[k])), used.push_back(fixes[k]);
    r.initial_alignment = AlignToFixes(from, used);
    const RigidMotion2& m = r.initial_alignment;
    aligned_from_dr.linear() = Eigen::AngleAxisd(m.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    aligned_from_dr.translation().head<2>() = m.Apply(Eigen::Vector2d::Zero());
  }
  double heading_bias = -r.initial_alignment.yaw_rad;  // logged yaw - true yaw

  // The manifold outlives the problem that refers to it.
  ceres::EigenQuaternionManifold quaternion_manifold;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  auto add_block = [&](int i) {
    problem.AddParameterBlock(blocks[i].t, 3);
    problem.AddParameterBlock(blocks[i].q, 4, &quaternion_manifold);
  };
  auto add_relative = [&](int i, int j, const Eigen::Isometry3d& measured, const Eigen::Matrix<double, 6, 6>& sqrt_info,
                          ceres::LossFunction* loss) {
    return problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RelativePoseCost, 6, 3, 4, 3, 4>(
                                        new RelativePoseCost(measured, sqrt_info)),
                                    loss, blocks[i].t, blocks[i].q, blocks[j].t, blocks[j].q);
  };
  double scale_error = 0.0;                 // the speed-scale variable
  double world_velocity[2] = {0.0, 0.0};    // the world-frame velocity error, m/s
  if (calibrate) {
    problem.AddParameterBlock(&scale_error, 1);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ZeroMeanPriorCost<1>, 1, 1>(
                                 new ZeroMeanPriorCost<1>(o.speed_scale_prior_sigma)),
                             nullptr, &scale_error);
    if (scale_held) {  // its sigma: the pairs' standard error
      scale_error = r.speed_scale_pairs.mean;
      r.speed_scale_sigma = r.speed_scale_pairs.sd / std::sqrt(static_cast<double>(r.speed_scale_pairs.pairs.size()));
      problem.SetParameterBlockConstant(&scale_error);
    }
    problem.AddParameterBlock(world_velocity, 2);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ZeroMeanPriorCost<2>, 2, 2>(
                                 new ZeroMeanPriorCost<2>(with_fixes ? o.fixes_world_velocity_prior_sigma_mps
                                                                     : o.world_velocity_prior_sigma_mps)),
                             nullptr, world_velocity);
    if (!o.estimate_world_velocity_error) problem.SetParameterBlockConstant(world_velocity);
  }
  // The covariance of step i -> i + 1 (diagonal in ping i's frame), seen in a frame rotated by
  // `frame_from_i` from ping i's.
  auto step_covariance_in = [&](int i, const Eigen::Matrix3d& frame_from_i) {
    const double step = std::max((dr_pose[i].inverse() * dr_pose[i + 1]).translation().norm(), 0.01);
    const double st = std::max(o.min_odometry_translation_sigma_m, o.odometry_translation_fraction * step);
    const double rp = o.odometry_roll_pitch_rad_per_sqrt_m * o.odometry_roll_pitch_rad_per_sqrt_m * step;
    const Eigen::Vector3d angular(rp, rp, o.odometry_yaw_rad_per_sqrt_m * o.odometry_yaw_rad_per_sqrt_m * step);
    Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
    cov.block<3, 3>(0, 0) = st * st * Eigen::Matrix3d::Identity();
    cov.block<3, 3>(3, 3) = frame_from_i * angular.asDiagonal() * frame_from_i.transpose();
    return cov;
  };
  // The steps' covariances between pings a and b of a swath, added up per axis (the closures
  // hanging between key poses by spacing take this).
  auto odometry_covariance = [&](int a, int b) {
    Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
    for (int i = std::min(a, b); i < std::max(a, b); ++i) cov += step_covariance_in(i, Eigen::Matrix3d::Identity());
    return cov;
  };
  // The error (translation, rotation) of a pose, as it moves a pose d further on (first order).
  auto carry = [](const Eigen::Vector3d& d) {
    Eigen::Matrix<double, 6, 6> ad = Eigen::Matrix<double, 6, 6>::Identity();
    ad.block<3, 3>(0, 3) << 0, d.z(), -d.y(), -d.z(), 0, d.x(), d.y(), -d.x(), 0;  // -[d]x
    return ad;
  };
  // The covariance of the DR motion from ping a to a later ping b of the same swath, in the
  // coordinates of WhitenedRelativePoseError (translation and rotation in a's frame): each step's
  // noise (independent, diagonal in the frame of the step's start) carried to b through the
  // steps after it, to first order. A rotation error at a step swings everything after it, so
  // over a long stretch the across-track variance grows with the cube of the length and
  // correlates with the yaw: this is the marginal of the per-ping chain between a and b.
  auto chain_covariance = [&](int a, int b) {
    Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
    const Eigen::Isometry3d a_inverse = dr_pose[a].inverse();
    Eigen::Isometry3d start = Eigen::Isometry3d::Identity();  // ping i in a's frame
    for (int i = a; i < b; ++i) {
      const Eigen::Isometry3d end = a_inverse * dr_pose[i + 1];
      const Eigen::Matrix<double, 6, 6> ad = carry(end.translation() - start.translation());  // on to i + 1
      cov = ad * cov * ad.transpose() + step_covariance_in(i, start.linear());
      start = end;
    }
    return cov;
  };
  auto add_odometry = [&](int k) {  // between key poses k and k + 1
    const int a = keys[k], b = keys[k + 1];
    const Eigen::Isometry3d measured = dr_pose[a].inverse() * dr_pose[b];
    const Eigen::Matrix<double, 6, 6> covariance = chain_covariance(a, b);
    Eigen::Matrix<double, 6, 6> sqrt_info;
    if (b == a + 1) {  // one step: its covariance is diagonal
      sqrt_info = covariance.diagonal().cwiseSqrt().cwiseInverse().asDiagonal();
    } else {
      const Eigen::Matrix<double, 6, 6> information = covariance.inverse();
      sqrt_info = Eigen::LLT<Eigen::Matrix<double, 6, 6>>(0.5 * (information + information.transpose())).matrixU();
    }
    if (calibrate)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CalibratedOdometryCost, 6, 3, 4, 3, 4, 1, 2>(
                                   new CalibratedOdometryCost(measured, time_s[b] - time_s[a], sqrt_info)),
                               nullptr, blocks[k].t, blocks[k].q, blocks[k + 1].t, blocks[k + 1].q, &scale_error,
                               world_velocity);
    else
      add_relative(k, k + 1, measured, sqrt_info, nullptr);
    ++r.odometry_factors;
  };
  // The closure factors in the problem: index into `closures`, residual block.
  std::vector<std::pair<int, ceres::ResidualBlockId>> closure_blocks;
  // Per closure factor: the residual's whitening U (r = U e) and the test's information, the
  // inverse of the covariance plus the floors.
  std::vector<std::pair<Eigen::Matrix<double, 6, 6>, Eigen::Matrix<double, 6, 6>>> closure_tests;
  Eigen::Matrix<double, 6, 6> gate_floor = Eigen::Matrix<double, 6, 6>::Zero();
  for (int k = 0; k < 3; ++k) {
    gate_floor(k, k) = o.closure_gate_min_sigma_m * o.closure_gate_min_sigma_m;
    gate_floor(3 + k, 3 + k) = o.closure_gate_min_sigma_rad * o.closure_gate_min_sigma_rad;
  }
  auto add_closure = [&](const LoopClosure& c) {
    const int i = first[c.swath_a] + c.ping_a, j = first[c.swath_b] + c.ping_b;
    const int ka = key_of[i], kb = key_of[j];
    // A closure at pings between key poses holds them through the DR from their key poses, which
    // the per-ping graph would let bend: the closure's covariance takes the DR's between them
    // (exactly the per-ping graph's marginal, to first order). With the error e of
    // WhitenedRelativePoseError and pose perturbations d_i, d_j (right, tangent: translation,
    // rotation): e ~ e0 + A d_i + B d_j, A = [-I, [t_ij]x; 0, -I], B = diag(R_ij, R_ij).
    Eigen::Matrix<double, 6, 6> covariance = o.closure_covariance_scale * c.covariance;
    if (keys[ka] != i || keys[kb] != j) {
      const Eigen::Vector3d d = c.a_from_b.translation();
      Eigen::Matrix3d cross;
      cross << 0, -d.z(), d.y(), d.z(), 0, -d.x(), -d.y(), d.x(), 0;
      Eigen::Matrix<double, 6, 6> a_jac = -Eigen::Matrix<double, 6, 6>::Identity(), b_jac = Eigen::Matrix<double, 6, 6>::Zero();
      a_jac.block<3, 3>(0, 3) = cross;
      b_jac.block<3, 3>(0, 0) = b_jac.block<3, 3>(3, 3) = c.a_from_b.linear();
      covariance += a_jac * odometry_covariance(keys[ka], i) * a_jac.transpose() +
                    b_jac * odometry_covariance(keys[kb], j) * b_jac.transpose();
    }
    const Eigen::Matrix<double, 6, 6> information = covariance.inverse();
    const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(0.5 * (information + information.transpose()));
    if (llt.info() != Eigen::Success) return;
    const Eigen::Matrix<double, 6, 6> sqrt_info = llt.matrixU();  // U^T U = information
    ceres::LossFunction* loss = o.closure_loss_scale > 0.0 ? new ceres::CauchyLoss(o.closure_loss_scale) : nullptr;
    ceres::ResidualBlockId block;
    if (keys[ka] == i && keys[kb] == j) {
      block = add_relative(ka, kb, c.a_from_b, sqrt_info, loss);
    } else {  // through the DR motion from each ping's key pose
      block = problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<OffsetRelativePoseCost, 6, 3, 4, 3, 4>(new OffsetRelativePoseCost(
              dr_pose[keys[ka]].inverse() * dr_pose[i], dr_pose[keys[kb]].inverse() * dr_pose[j], c.a_from_b, sqrt_info)),
          loss, blocks[ka].t, blocks[ka].q, blocks[kb].t, blocks[kb].q);
    }
    closure_blocks.emplace_back(static_cast<int>(&c - closures.data()), block);
    closure_tests.emplace_back(sqrt_info, (covariance + gate_floor).inverse());
    ++r.closure_factors;
  };
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  solver.num_threads = o.threads > 0 ? o.threads : HardwareThreads();
  solver.logging_type = ceres::SILENT;
  auto solve = [&](int iterations) {
    const auto start = std::chrono::steady_clock::now();
    solver.max_num_iterations = iterations;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    if (r.solves == 0) r.initial_cost = summary.initial_cost;
    r.final_cost = summary.final_cost;
    r.converged = summary.termination_type == ceres::CONVERGENCE;
    ++r.solves;
    r.solve_s.push_back(Seconds(start));
    spdlog::debug("pose graph: solve {}: {} iterations in {:.2f} s (preprocessing {:.2f} s, linear solver {:.2f} s, "
                  "residuals {:.2f} s, Jacobians {:.2f} s), cost {:.6g} -> {:.6g}",
                  r.solves, summary.iterations.size(), r.solve_s.back(), summary.preprocessor_time_in_seconds,
                  summary.linear_solver_time_in_seconds, summary.residual_evaluation_time_in_seconds,
                  summary.jacobian_evaluation_time_in_seconds, summary.initial_cost, summary.final_cost);
    for (const ceres::IterationSummary& it : summary.iterations)
      spdlog::trace("pose graph: iteration {}: cost {:.9g}, change {:.3g}, step {}, |step| {:.3g}, tr radius {:.3g}", it.iteration, it.cost, it.cost_change, it.step_is_successful, it.step_norm, it.trust_region_radius);
  };

  // Valid closures only (pings inside their swaths), by the later swath.
  std::vector<std::vector<const LoopClosure*>> closures_of(dr.size());
  for (const LoopClosure& c : closures)
    if (valid(c)) closures_of[std::max(c.swath_a, c.swath_b)].push_back(&c);

  // The heading factors: the INS heading with its bias, weighted by the distance each ping stands for.
  if (estimate_heading) {
    problem.AddParameterBlock(&heading_bias, 1);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ZeroMeanPriorCost<1>, 1, 1>(
                                 new ZeroMeanPriorCost<1>(o.heading_bias_prior_sigma_rad)),
                             nullptr, &heading_bias);
  }
  auto add_heading = [&](int k) {  // for key pose k, standing for the track since the previous one
    if (!estimate_heading) return;
    const int i = keys[k], other = k > 0 ? keys[k - 1] : keys[std::min(1, m - 1)];
    const double step = std::max((dr_pose[i].translation() - dr_pose[other].translation()).head<2>().norm(), 0.01);
    const double sigma = o.heading_sigma_rad * std::sqrt(o.heading_correlation_m / step);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<HeadingCost, 1, 4, 1>(
                                 new HeadingCost(pings[i]->rpy_rad.z(), sigma)),
                             nullptr, blocks[k].q, &heading_bias);
  };
  // The fix factors, added with the later of their two pings (the factor refers to both, also at
  // alpha 0: a fix at the last ping of a swath waits for the next one); (fix index, residual block).
  std::vector<std::vector<int>> fixes_of(dr.size());
  for (const int k : placed) {
    const int last = std::min(placement[k].ping + 1, n - 1);
    const int swath = static_cast<int>(std::upper_bound(first.begin(), first.end(), last) - first.begin()) - 1;
    fixes_of[swath].push_back(k);
  }
  std::vector<std::pair<int, ceres::ResidualBlockId>> fix_blocks;
  auto add_fix = [&](int k) {
    const FixPlacement& p = placement[k];
    const int j = std::min(p.ping + 1, n - 1);
    fix_blocks.emplace_back(k, problem.AddResidualBlock(
                                   new ceres::AutoDiffCostFunction<PositionFixCost, 2, 3, 3>(
                                       new PositionFixCost(fixes[k].position_m, p.alpha, fixes[k].sigma_m)),
                                   o.fix_loss_scale > 0.0 ? new ceres::CauchyLoss(o.fix_loss_scale) : nullptr,
                                   blocks[key_index[p.ping]].t, blocks[key_index[j]].t));
  };

  blocks[0] = FromIsometry(aligned_from_dr * dr_pose[0]);
  add_block(0);
  if (with_fixes) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<DepthAttitudePriorCost, 3, 3, 4>(
                                 new DepthAttitudePriorCost(dr_pose[0], o.prior_sigma_m, o.prior_sigma_rad)),
                             nullptr, blocks[0].t, blocks[0].q);
  } else {
    Eigen::Matrix<double, 6, 6> sqrt_info = Eigen::Matrix<double, 6, 6>::Zero();
    for (int k = 0; k < 3; ++k) sqrt_info(k, k) = 1.0 / o.prior_sigma_m, sqrt_info(3 + k, 3 + k) = 1.0 / o.prior_sigma_rad;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PosePriorCost, 6, 3, 4>(new PosePriorCost(dr_pose[0], sqrt_info)),
                             nullptr, blocks[0].t, blocks[0].q);
  }
  add_heading(0);
  for (size_t s = 0; s < dr.size(); ++s) {
    // New poses continue from the last solved one along the DR motion.
    for (int k = std::max(first_key[s], 1); k < first_key[s + 1]; ++k) {
      const int a = keys[k - 1], b = keys[k];
      Eigen::Isometry3d step = dr_pose[a].inverse() * dr_pose[b];
      const Eigen::Vector3d drift(world_velocity[0] * (time_s[b] - time_s[a]), world_velocity[1] * (time_s[b] - time_s[a]),
                                  0.0);
      const Eigen::Vector3d drift_in_body = ToIsometry(blocks[k - 1]).linear().transpose() * drift;
      step.translation().head<2>() = (step.translation().head<2>() - drift_in_body.head<2>()) / (1.0 + scale_error);
      blocks[k] = FromIsometry(ToIsometry(blocks[k - 1]) * step);
      add_block(k);
      add_odometry(k - 1);
      add_heading(k);
    }
    for (const LoopClosure* c : closures_of[s]) add_closure(*c);
    for (const int k : fixes_of[s]) add_fix(k);
    if (o.incremental && (!closures_of[s].empty() || !fixes_of[s].empty()) && s + 1 < dr.size()) {
      // The new swath is placed against the solved ones, held: the cost is the new swath's, not
      // the survey's (the final solve frees them all).
      for (int k = 0; k < first_key[s]; ++k) problem.SetParameterBlockConstant(blocks[k].t), problem.SetParameterBlockConstant(blocks[k].q);
      solve(o.incremental_iterations);
      for (int k = 0; k < first_key[s]; ++k) problem.SetParameterBlockVariable(blocks[k].t), problem.SetParameterBlockVariable(blocks[k].q);
    }
  }
  if (r.closure_factors == 0 && fix_blocks.empty()) {  // nothing to correct: DR exactly as it came
    if (report) *report = r;
    return dr;
  }
  r.incremental_solves = r.solves;
  solve(o.final_iterations);
  // Closure factor k's error (translation in ping a's frame, rotation vector) at the current
  // solution, without the robust loss.
  auto closure_error = [&](size_t k) {
    double residual[6];
    problem.EvaluateResidualBlock(closure_blocks[k].second, /*apply_loss_function=*/false, nullptr, residual, nullptr);
    return Eigen::Matrix<double, 6, 1>(closure_tests[k].first.triangularView<Eigen::Upper>().solve(
        Eigen::Map<const Eigen::Matrix<double, 6, 1>>(residual)));
  };
  // Removes the closure factors marked in `remove` from the problem, listing them in `removed`.
  auto remove_closures = [&](const std::vector<bool>& remove, std::vector<int>& removed) {
    std::vector<std::pair<int, ceres::ResidualBlockId>> kept;
    std::vector<std::pair<Eigen::Matrix<double, 6, 6>, Eigen::Matrix<double, 6, 6>>> kept_tests;
    for (size_t k = 0; k < closure_blocks.size(); ++k) {
      if (remove[k]) {
        problem.RemoveResidualBlock(closure_blocks[k].second);
        removed.push_back(closure_blocks[k].first);
        --r.closure_factors;
      } else {
        kept.push_back(closure_blocks[k]), kept_tests.push_back(closure_tests[k]);
      }
    }
    closure_blocks = std::move(kept);
    closure_tests = std::move(kept_tests);
  };
  // The graph's tests: the closures and the fixes whose residual the solution cannot explain are
  // removed together, and the graph is re-solved.
  const int rounds = std::max(o.closure_gate_chi2 > 0.0 ? o.closure_gate_rounds : 0,
                              o.fix_gate_chi2 > 0.0 && with_fixes ? o.fix_gate_rounds : 0);
  for (int round = 0; round < rounds; ++round) {
    std::vector<size_t> failing_fixes;
    for (size_t k = 0; o.fix_gate_chi2 > 0.0 && round < o.fix_gate_rounds && k < fix_blocks.size(); ++k) {
      double residual[2];
      problem.EvaluateResidualBlock(fix_blocks[k].second, /*apply_loss_function=*/false, nullptr, residual, nullptr);
      if (residual[0] * residual[0] + residual[1] * residual[1] > o.fix_gate_chi2) failing_fixes.push_back(k);
    }
    std::vector<bool> failing(closure_blocks.size(), false);
    for (size_t k = 0; o.closure_gate_chi2 > 0.0 && round < o.closure_gate_rounds && k < closure_blocks.size(); ++k) {
      const Eigen::Matrix<double, 6, 1> error = closure_error(k);
      failing[k] = error.dot(closure_tests[k].second * error) > o.closure_gate_chi2;
    }
    if (std::find(failing.begin(), failing.end(), true) == failing.end() && failing_fixes.empty()) break;
    // Remove the failing closures and fixes from the solution; those pulled by the removed ones
    // may pass in the next round.
    std::vector<bool> remove_fix(fix_blocks.size(), false);
    for (const size_t k : failing_fixes) {
      problem.RemoveResidualBlock(fix_blocks[k].second);
      r.fix_outcomes[fix_blocks[k].first] = FixOutcome::kRejected;
      remove_fix[k] = true;
    }
    std::vector<std::pair<int, ceres::ResidualBlockId>> kept_fixes;
    for (size_t k = 0; k < fix_blocks.size(); ++k)
      if (!remove_fix[k]) kept_fixes.push_back(fix_blocks[k]);
    fix_blocks = std::move(kept_fixes);
    remove_closures(failing, r.rejected_closures);
    solve(o.final_iterations);
  }
  // The pair test: the pair whose closures disagree most with the graph across track, in the
  // median, loses them all while that median exceeds the limit.
  auto pair_of = [&](size_t k) {  // closure factor k's swath pair, lower swath first
    const LoopClosure& c = closures[closure_blocks[k].first];
    return std::make_pair(std::min(c.swath_a, c.swath_b), std::max(c.swath_a, c.swath_b));
  };
  for (int round = 0; o.pair_gate_max_median_m > 0.0 && round < o.pair_gate_rounds; ++round) {
    std::map<std::pair<int, int>, std::vector<double>> across_of_pair;
    for (size_t k = 0; k < closure_blocks.size(); ++k) across_of_pair[pair_of(k)].push_back(closure_error(k)(1));
    // Candidates over the limit, worst first. A pair is only removed while other closures still
    // tie its two swaths (through other swaths): without them its residual is its disagreement
    // with the DR alone, which the acceptance tests have judged already.
    std::vector<std::pair<double, std::pair<int, int>>> over;
    for (auto& [pair, across] : across_of_pair) {
      std::nth_element(across.begin(), across.begin() + across.size() / 2, across.end());
      const double median = std::abs(across[across.size() / 2]);
      if (median > o.pair_gate_max_median_m) over.push_back({median, pair});
    }
    std::sort(over.begin(), over.end(), std::greater<>());
    auto tied_without = [&](const std::pair<int, int>& removed) {
      std::vector<bool> reached(dr.size(), false);
      std::vector<int> stack = {removed.first};
      reached[removed.first] = true;
      while (!stack.empty()) {
        const int s = stack.back();
        stack.pop_back();
        for (const auto& [pair, across] : across_of_pair) {
          if (pair == removed || (pair.first != s && pair.second != s)) continue;
          const int other = pair.first == s ? pair.second : pair.first;
          if (!reached[other]) reached[other] = true, stack.push_back(other);
        }
      }
      return static_cast<bool>(reached[removed.second]);
    };
    std::pair<int, int> worst{-1, -1};
    double worst_median = 0.0;
    for (const auto& [median, pair] : over)
      if (tied_without(pair)) {
        worst = pair, worst_median = median;
        break;
      }
    if (worst.first < 0) break;
    r.rejected_pairs.push_back(worst);
    spdlog::debug("pose graph: swath pair {}-{} disagrees with the graph by {:.3f} m across track (median): its closures removed",
                  worst.first, worst.second, worst_median);
    std::vector<bool> remove(closure_blocks.size(), false);
    for (size_t k = 0; k < closure_blocks.size(); ++k) remove[k] = pair_of(k) == worst;
    remove_closures(remove, r.pair_rejected_closures);
    solve(o.final_iterations);
  }
  std::sort(r.rejected_closures.begin(), r.rejected_closures.end());
  std::sort(r.pair_rejected_closures.begin(), r.pair_rejected_closures.end());
  r.speed_scale_error = scale_error;
  r.world_velocity_error_mps = Eigen::Vector2d(world_velocity[0], world_velocity[1]);
  if (calibrate || estimate_heading) {
    ceres::Covariance::Options covariance_options;
    // The sigmas' last digits still change from run to run with Debian's default BLAS (ATLAS,
    // under SuiteSparseQR); with the reference BLAS they do not. Eigen's sparse QR, used for the
    // relative poses, would take minutes on a whole graph.
    covariance_options.num_threads = 1;
    covariance_options.algorithm_type = ceres::SPARSE_QR;
    ceres::Covariance covariance(covariance_options);
    std::vector<std::pair<const double*, const double*>> wanted;
    if (calibrate && !scale_held) wanted.emplace_back(&scale_error, &scale_error);
    if (estimate_heading) wanted.emplace_back(&heading_bias, &heading_bias);
    if (!wanted.empty() && covariance.Compute(wanted, &problem)) {
      double variance = 0.0;
      if (calibrate && !scale_held && covariance.GetCovarianceBlock(&scale_error, &scale_error, &variance))
        r.speed_scale_sigma = std::sqrt(std::max(variance, 0.0));
      if (estimate_heading && covariance.GetCovarianceBlock(&heading_bias, &heading_bias, &variance))
        r.heading_bias_sigma_rad = std::sqrt(std::max(variance, 0.0));
    }
  }
  if (calibrate) {
    r.speed_scale_used = true;  // kept also when its sigma could not be computed (sigma 0)
    if (!scale_held && std::abs(scale_error) < o.speed_scale_min_significance * r.speed_scale_sigma) {
      scale_error = 0.0;
      problem.SetParameterBlockConstant(&scale_error);
      solve(o.final_iterations);
      r.speed_scale_used = false;
    }
  }

  r.heading_bias_estimated = estimate_heading;
  r.heading_bias_rad = estimate_heading ? heading_bias : 0.0;
  for (const int k : placed) {
    const FixPlacement& p = placement[k];
    const int j = key_index[std::min(p.ping + 1, n - 1)], i = key_index[p.ping];
    const Eigen::Vector2d a(blocks[i].t[0], blocks[i].t[1]), b(blocks[j].t[0], blocks[j].t[1]);
    r.fix_residual_m[k] = (1.0 - p.alpha) * a + p.alpha * b - fixes[k].position_m;
    if (r.fix_outcomes[k] == FixOutcome::kUsed) ++r.fixes_used;
    else ++r.fixes_rejected;
  }

  // Key poses as solved. The pings between two, a and b, take the per-ping graph's answer given
  // a and b, to first order: the DR chain (calibrated, when it is) from a, bent by the part of
  // b's disagreement e_b with it that each stretch explains, E[d_i | e_b] = C_i Ad(i->b)^T C_b^-1 e_b
  // (C_i: the chain's covariance from a to i; Ad(i->b) carries i's error to b).
  std::vector<Trajectory> out = dr;
  auto calibrated_motion = [&](const Eigen::Isometry3d& world_from_a, int a, int i) {  // a to i, a's frame
    Eigen::Isometry3d motion = dr_pose[a].inverse() * dr_pose[i];
    const double dt = time_s[i] - time_s[a];
    const Eigen::Vector3d drift_in_a =
        world_from_a.linear().transpose() * Eigen::Vector3d(world_velocity[0] * dt, world_velocity[1] * dt, 0.0);
    motion.translation().head<2>() = (motion.translation().head<2>() - drift_in_a.head<2>()) / (1.0 + scale_error);
    return motion;
  };
  auto set_ping = [&](size_t s, int i, const Eigen::Isometry3d& pose) {
    out[s][i - first[s]].position_m = pose.translation();
    out[s][i - first[s]].rpy_rad = RollPitchYawFromRotation(pose.linear());
  };
  for (size_t s = 0; s < dr.size(); ++s)
    for (int k = first_key[s]; k < first_key[s + 1]; ++k) {
      const int a = keys[k];
      const Eigen::Isometry3d world_from_a = ToIsometry(blocks[k]);
      set_ping(s, a, world_from_a);
      if (k + 1 == first_key[s + 1] || keys[k + 1] == a + 1) continue;
      const int b = keys[k + 1];
      const Eigen::Isometry3d a_from_b = world_from_a.inverse() * ToIsometry(blocks[k + 1]);
      const Eigen::Isometry3d a_from_b_chain = calibrated_motion(world_from_a, a, b);
      Eigen::Matrix<double, 6, 1> e_b;
      e_b.head<3>() = a_from_b.translation() - a_from_b_chain.translation();
      const Eigen::AngleAxisd rotation_error(a_from_b.linear() * a_from_b_chain.linear().transpose());
      e_b.tail<3>() = rotation_error.angle() * rotation_error.axis();
      const Eigen::Matrix<double, 6, 1> gain = chain_covariance(a, b).ldlt().solve(e_b);
      const Eigen::Isometry3d a_inverse = dr_pose[a].inverse();
      const Eigen::Vector3d b_in_a = (a_inverse * dr_pose[b]).translation();
      Eigen::Matrix<double, 6, 6> c_i = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Isometry3d start = Eigen::Isometry3d::Identity();  // ping i - 1 in a's (DR) frame
      for (int i = a + 1; i < b; ++i) {
        const Eigen::Isometry3d end = a_inverse * dr_pose[i];
        const Eigen::Matrix<double, 6, 6> ad_step = carry(end.translation() - start.translation());
        c_i = ad_step * c_i * ad_step.transpose() + step_covariance_in(i - 1, start.linear());
        const Eigen::Matrix<double, 6, 1> d_i = c_i * carry(b_in_a - end.translation()).transpose() * gain;
        Eigen::Isometry3d a_from_i = calibrated_motion(world_from_a, a, i);
        a_from_i.translation() += d_i.head<3>();
        const double angle = d_i.tail<3>().norm();
        if (angle > 0.0) a_from_i.linear() = Eigen::AngleAxisd(angle, d_i.tail<3>() / angle).toRotationMatrix() * a_from_i.linear();
        set_ping(s, i, world_from_a * a_from_i);
        start = end;
      }
    }
  if (report) *report = r;
  return out;
}

}  // namespace sss::slam
