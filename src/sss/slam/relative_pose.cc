#include "sss/slam/relative_pose.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include <ceres/ceres.h>

#include "sss/core/parallel.h"
#include "sss/slam/costs.h"
#include "sss/slam/pose_covariance.h"

namespace sss::slam {
namespace {

// The world point of a raw pixel along the swath's DR (empty in the water column).
std::optional<Eigen::Vector3d> SeabedPoint(const image::SwathGeoreference& geo, double ping, double bin) {
  return geo.WorldOfRawPixel(std::clamp(ping, 0.0, geo.NumPings() - 1.0), bin);
}

struct DepthPrior {
  double depth_m, sigma_m;
};

// The seabed depth expected at a landmark seen by pings a and b (see RelativePoseOptions):
// the two pings' own, or the nearest nadir of the survey when that is the more precise.
DepthPrior SeabedDepthPrior(const PingNav& a, const PingNav& b, const Eigen::Vector3d& landmark,
                            const NadirDepthMap* nadirs, const RelativePoseOptions& o) {
  const Eigen::Vector2d nadir_a = a.position_m.head<2>(), nadir_b = b.position_m.head<2>();
  const double seabed_a = a.position_m.z() + a.altitude_m, seabed_b = b.position_m.z() + b.altitude_m;
  const double da = (nadir_a - landmark.head<2>()).norm(), db = (nadir_b - landmark.head<2>()).norm();
  const Eigen::Vector2d ab = nadir_b - nadir_a;
  const double f = ab.squaredNorm() > 1e-6 ? (landmark.head<2>() - nadir_a).dot(ab) / ab.squaredNorm() : -1.0;
  DepthPrior prior{da <= db ? seabed_a : seabed_b,
                   std::max(o.min_depth_prior_sigma_m, o.depth_prior_sigma_per_m * std::min(da, db))};
  if (o.depth_prior_interpolate && f > 0.0 && f < 1.0)
    prior = {(1.0 - f) * seabed_a + f * seabed_b,
             std::max(o.min_depth_prior_sigma_m, o.depth_prior_between_sigma_per_m * std::min(da, db))};
  if (nadirs && o.depth_prior_any_swath) {
    const std::optional<NadirDepth> nearest = nadirs->Nearest(landmark.head<2>(), std::min(da, db));
    if (nearest) {
      const double sigma = std::max(o.depth_map_min_sigma_m, o.depth_prior_sigma_per_m * nearest->distance_m);
      if (sigma < prior.sigma_m) prior = {nearest->depth_m, sigma};
    }
  }
  return prior;
}

}  // namespace

std::string RelativePoseOptions::Check() const {
  if (!(sigma_range_m > 0.0)) return "sigma_range_m: expected a number > 0";
  if (!(beam_width_rad > 0.0)) return "beam_width_rad: expected a number > 0";
  if (!(sigma_x_per_dx >= 0.0) || !(sigma_y_per_dy >= 0.0)) return "sigma_x_per_dx, sigma_y_per_dy: expected numbers >= 0";
  if (!(min_sigma_xy_m > 0.0) || !(sigma_z_m > 0.0)) return "min_sigma_xy_m, sigma_z_m: expected numbers > 0";
  if (!(sigma_roll_pitch_rad > 0.0) || !(sigma_yaw_rad > 0.0)) return "sigma_roll_pitch_rad, sigma_yaw_rad: expected numbers > 0";
  if (!(depth_prior_sigma_per_m > 0.0) || !(min_depth_prior_sigma_m > 0.0) || !(depth_prior_between_sigma_per_m > 0.0))
    return "depth_prior_sigma_per_m, depth_prior_between_sigma_per_m, min_depth_prior_sigma_m: expected numbers > 0";
  if (!(depth_map_cell_m > 0.0) || !std::isfinite(depth_map_cell_m)) return "depth_map_cell_m: expected a number > 0";
  if (!(depth_map_min_sigma_m > 0.0)) return "depth_map_min_sigma_m: expected a number > 0";
  if (!(group_window_m >= 0.0)) return "group_window_m: expected a number >= 0";
  if (max_matches_per_problem < 1 || min_matches_per_problem < 1)
    return "max_matches_per_problem, min_matches_per_problem: expected integers >= 1";
  if (const std::string e = consistency.Check(); !e.empty()) return "consistency." + e;
  if (!(min_disagreement_reduction >= 1.0)) return "min_disagreement_reduction: expected a number >= 1";
  if (!(accept_disagreement_m >= 0.0)) return "accept_disagreement_m: expected a number >= 0";
  if (max_iterations < 1) return "max_iterations: expected an integer >= 1";
  return "";
}

RelativePoseResult EstimateRelativePose(const std::vector<PixelMatch>& matches, int anchor_a, int anchor_b,
                                        const std::vector<image::SwathGeoreference>& geos,
                                        const SonarDescription& sonar, const RelativePoseOptions& o,
                                        const NadirDepthMap* nadirs) {
  RelativePoseResult result;
  if (matches.empty()) return result;
  const int sa = matches.front().swath_a, sb = matches.front().swath_b;
  const Trajectory& nav_a = geos[sa].trajectory();
  const Trajectory& nav_b = geos[sb].trajectory();
  const Eigen::Isometry3d world_from_a = WorldFromBodyAtPing(nav_a, anchor_a);
  const Eigen::Isometry3d world_from_b = WorldFromBodyAtPing(nav_b, anchor_b);
  const Eigen::Isometry3d a_from_b_dr = world_from_a.inverse() * world_from_b;
  const Eigen::Quaterniond q_dr(a_from_b_dr.linear());
  const Eigen::Vector3d t_dr = a_from_b_dr.translation();

  double t[3] = {t_dr.x(), t_dr.y(), t_dr.z()};
  double omega[3] = {0.0, 0.0, 0.0};
  // The matches whose two pixels both reach the seabed, with their DR seabed points.
  std::vector<const PixelMatch*> used;
  std::vector<Eigen::Vector3d> landmark;
  std::vector<Eigen::Vector3d> point_a, point_b;
  for (const PixelMatch& m : matches) {
    const std::optional<Eigen::Vector3d> pa = SeabedPoint(geos[sa], m.ping_a, m.bin_a);
    const std::optional<Eigen::Vector3d> pb = SeabedPoint(geos[sb], m.ping_b, m.bin_b);
    if (!pa || !pb) continue;
    used.push_back(&m);
    point_a.push_back(*pa);
    point_b.push_back(*pb);
    landmark.push_back(0.5 * (*pa + *pb));
  }
  if (landmark.empty()) return result;
  result.landmarks.resize(landmark.size());
  ceres::Problem problem;
  for (size_t k = 0; k < used.size(); ++k) {
    const PixelMatch& m = *used[k];
    double* x = landmark[k].data();
    result.landmarks[k].initial_m = landmark[k];
    const Side side_a = sonar.SideOfColumn(m.bin_a), side_b = sonar.SideOfColumn(m.bin_b);
    const Eigen::Isometry3d world_from_sensor_a = WorldFromSensorAtPing(nav_a, m.ping_a, sonar, side_a);
    const Eigen::Isometry3d b_from_sensor = world_from_b.inverse() * WorldFromSensorAtPing(nav_b, m.ping_b, sonar, side_b);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<FixedPoseKeypointCost, 2, 3>(new FixedPoseKeypointCost(
            world_from_sensor_a, sonar.SlantRangeOfColumn(m.bin_a), o.sigma_range_m, o.beam_width_rad)),
        nullptr, x);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<RelativeKeypointCost, 2, 3, 3, 3>(new RelativeKeypointCost(
            world_from_a, q_dr, b_from_sensor, sonar.SlantRangeOfColumn(m.bin_b), o.sigma_range_m, o.beam_width_rad)),
        nullptr, t, omega, x);
    if (o.depth_prior) {
      const DepthPrior prior = SeabedDepthPrior(
          nav_a[static_cast<size_t>(std::clamp(std::lround(m.ping_a), 0L, static_cast<long>(nav_a.size()) - 1))],
          nav_b[static_cast<size_t>(std::clamp(std::lround(m.ping_b), 0L, static_cast<long>(nav_b.size()) - 1))],
          landmark[k], nadirs, o);
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LandmarkDepthPriorCost, 1, 3>(
                                   new LandmarkDepthPriorCost(prior.depth_m, prior.sigma_m)),
                               nullptr, x);
    }
  }
  const Eigen::Vector3d sigma_t(std::max(o.min_sigma_xy_m, o.sigma_x_per_dx * std::abs(t_dr.x())),
                                std::max(o.min_sigma_xy_m, o.sigma_y_per_dy * std::abs(t_dr.y())), o.sigma_z_m);
  const Eigen::Vector3d sigma_rot(o.sigma_roll_pitch_rad, o.sigma_roll_pitch_rad, o.sigma_yaw_rad);
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RelativePosePriorCost, 6, 3, 3>(
                               new RelativePosePriorCost(t_dr, sigma_t, sigma_rot)),
                           nullptr, t, omega);

  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_SCHUR;
  solver.max_num_iterations = o.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  for (size_t i = 0; i < landmark.size(); ++i) result.landmarks[i].position_m = landmark[i];

  LoopClosure& c = result.closure;
  c.swath_a = sa;
  c.swath_b = sb;
  c.ping_a = anchor_a;
  c.ping_b = anchor_b;
  c.matches = static_cast<int>(landmark.size());
  c.a_from_b.linear() = RelativeRotation(omega, q_dr);
  c.a_from_b.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  // Disagreement: b's seabed points moved rigidly with b's pose correction.
  const Eigen::Isometry3d correction = world_from_a * c.a_from_b * world_from_b.inverse();
  double before = 0.0, after = 0.0;
  for (size_t i = 0; i < point_a.size(); ++i) {
    before += (point_a[i] - point_b[i]).norm();
    after += (point_a[i] - correction * point_b[i]).norm();
  }
  c.disagreement_before_m = before / static_cast<double>(point_a.size());
  c.disagreement_after_m = after / static_cast<double>(point_a.size());
  if (summary.termination_type != ceres::CONVERGENCE) {
    result.outcome = ProblemOutcome::kNotConverged;
    return result;
  }
  // The covariance of (t, omega): the inverse of the Schur complement of the landmarks in J^T J
  // (each residual sees at most one landmark, so their block is block-diagonal, 3 x 3 each). The
  // same matrix as Ceres's Covariance (QR of the whole Jacobian) computes, in a thirtieth of the
  // time; rank deficiency shows as a block or complement that is not positive definite.
  const std::optional<Eigen::Matrix<double, 6, 6>> covariance = PoseCovariance(problem, t, omega, landmark);
  if (!covariance) {
    result.outcome = ProblemOutcome::kNoCovariance;
    return result;
  }
  c.covariance = *covariance;
  if (!c.covariance.allFinite() || c.covariance.ldlt().info() != Eigen::Success) {
    result.outcome = ProblemOutcome::kNoCovariance;
    return result;
  }
  result.outcome = ProblemOutcome::kAccepted;
  if (o.acceptance == ClosureAcceptance::kDisagreementReduction) {
    const bool reduced = c.disagreement_after_m * o.min_disagreement_reduction < c.disagreement_before_m;
    if (!reduced && c.disagreement_after_m > o.accept_disagreement_m) result.outcome = ProblemOutcome::kDisagreementNotReduced;
  }
  return result;
}

std::vector<LoopClosure> EstimateLoopClosures(const std::vector<PixelMatch>& matches,
                                              const std::vector<Trajectory>& navigation, const SonarDescription& sonar,
                                              const RelativePoseOptions& o, ClosureReport* report,
                                              std::vector<LandmarkEstimate>* landmarks, std::vector<LoopClosure>* all) {
  std::vector<image::SwathGeoreference> geos;
  geos.reserve(navigation.size());
  for (const Trajectory& nav : navigation)
    geos.emplace_back(nav, sonar, sonar.SlantAxis(), image::SeabedModel::kFlat);

  // Group the matches per swath pair (a < b) and per window along swath a.
  std::map<std::tuple<int, int, long>, std::vector<PixelMatch>> groups;
  std::vector<std::vector<double>> along(navigation.size());
  for (size_t s = 0; s < navigation.size(); ++s) {
    double d = 0.0;
    for (size_t p = 0; p < navigation[s].size(); ++p) {
      if (p > 0) d += (navigation[s][p].position_m - navigation[s][p - 1].position_m).head<2>().norm();
      along[s].push_back(d);
    }
  }
  long serial = 0;
  for (PixelMatch m : matches) {
    if (m.swath_a == m.swath_b || m.swath_a < 0 || m.swath_b < 0 || m.swath_a >= static_cast<int>(navigation.size()) ||
        m.swath_b >= static_cast<int>(navigation.size()))
      continue;
    if (m.swath_a > m.swath_b) {
      std::swap(m.swath_a, m.swath_b);
      std::swap(m.ping_a, m.ping_b);
      std::swap(m.bin_a, m.bin_b);
    }
    const auto& d = along[m.swath_a];
    const int p = std::clamp(static_cast<int>(std::lround(m.ping_a)), 0, static_cast<int>(d.size()) - 1);
    const long window = o.group_window_m > 0.0 ? static_cast<long>(std::floor(d[p] / o.group_window_m)) : serial++;
    groups[{m.swath_a, m.swath_b, window}].push_back(m);
  }
  struct Job {
    std::vector<PixelMatch> matches;
    int anchor_a, anchor_b;
  };
  std::vector<Job> jobs;
  for (auto& [key, group] : groups) {
    if (static_cast<int>(group.size()) < o.min_matches_per_problem) continue;
    std::sort(group.begin(), group.end(), [](const PixelMatch& x, const PixelMatch& y) {
      return x.ping_a != y.ping_a ? x.ping_a < y.ping_a : x.bin_a < y.bin_a;
    });
    Job job;
    const size_t n = group.size(), keep = std::min<size_t>(n, o.max_matches_per_problem);
    for (size_t i = 0; i < keep; ++i) job.matches.push_back(group[i * n / keep]);
    std::vector<double> pa, pb;
    for (const PixelMatch& m : job.matches) pa.push_back(m.ping_a), pb.push_back(m.ping_b);
    std::nth_element(pa.begin(), pa.begin() + pa.size() / 2, pa.end());
    std::nth_element(pb.begin(), pb.begin() + pb.size() / 2, pb.end());
    job.anchor_a = std::clamp(static_cast<int>(std::lround(pa[pa.size() / 2])), 0, geos[std::get<0>(key)].NumPings() - 1);
    job.anchor_b = std::clamp(static_cast<int>(std::lround(pb[pb.size() / 2])), 0, geos[std::get<1>(key)].NumPings() - 1);
    jobs.push_back(std::move(job));
  }
  const NadirDepthMap nadirs = o.depth_prior && o.depth_prior_any_swath
                                   ? NadirDepthMap(navigation, o.depth_map_cell_m) : NadirDepthMap();
  std::vector<RelativePoseResult> results(jobs.size());
  ParallelFor(0, static_cast<int>(jobs.size()), [&](int j) {
    results[j] = EstimateRelativePose(jobs[j].matches, jobs[j].anchor_a, jobs[j].anchor_b, geos, sonar, o,
                                      nadirs.empty() ? nullptr : &nadirs);
  }, o.threads);

  std::vector<LoopClosure> outcomes;
  for (RelativePoseResult& res : results) {
    res.closure.outcome = res.outcome;
    outcomes.push_back(res.closure);
  }
  if (o.acceptance == ClosureAcceptance::kConsistency) TestClosureConsistency(outcomes, navigation, o.consistency);
  std::vector<LoopClosure> closures;
  for (size_t k = 0; k < outcomes.size(); ++k) {
    if (outcomes[k].outcome != ProblemOutcome::kAccepted) continue;
    closures.push_back(outcomes[k]);
    if (landmarks) landmarks->insert(landmarks->end(), results[k].landmarks.begin(), results[k].landmarks.end());
  }
  if (report) *report = ClosureReport::Of(outcomes);
  if (all) *all = std::move(outcomes);
  return closures;
}

ClosureReport ClosureReport::Of(const std::vector<LoopClosure>& outcomes) {
  ClosureReport r;
  for (const LoopClosure& c : outcomes) {
    ++r.problems;
    switch (c.outcome) {
      case ProblemOutcome::kAccepted: ++r.accepted; break;
      case ProblemOutcome::kNotConverged: ++r.not_converged; break;
      case ProblemOutcome::kNoCovariance: ++r.no_covariance; break;
      case ProblemOutcome::kDisagreementNotReduced: ++r.disagreement_not_reduced; break;
      case ProblemOutcome::kNoGeometry: ++r.no_geometry; break;
      case ProblemOutcome::kInconsistentWithDr: ++r.inconsistent_with_dr; break;
      case ProblemOutcome::kInconsistentWithPair: ++r.inconsistent_with_pair; break;
      case ProblemOutcome::kRejectedByGraph: ++r.rejected_by_graph; break;
      case ProblemOutcome::kTooUncertain: ++r.too_uncertain; break;
      case ProblemOutcome::kPairInconsistentWithGraph: ++r.pair_inconsistent_with_graph; break;
    }
  }
  return r;
}

}  // namespace sss::slam
