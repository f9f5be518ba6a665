#include "sss/eval/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include <fmt/format.h>

namespace sss::eval {
namespace {

// Distances travelled are sums of many steps: compare them with this slack, m.
constexpr double kTravelledSlackM = 1e-6;

// Poses and travelled distances of all pings in survey order.
struct Flattened {
  std::vector<Eigen::Isometry3d> world_from_body;
  std::vector<double> travelled_m;
};

Flattened Flatten(const std::vector<Trajectory>& trajectories) {
  Flattened f;
  double travelled = 0.0;
  const PingNav* previous = nullptr;
  for (const Trajectory& swath : trajectories)
    for (const PingNav& nav : swath) {
      if (previous) travelled += (nav.position_m - previous->position_m).norm();
      previous = &nav;
      f.world_from_body.push_back(nav.WorldFromBody());
      f.travelled_m.push_back(travelled);
    }
  return f;
}

}  // namespace

void CheckSameShape(const std::vector<Trajectory>& estimate, const std::vector<Trajectory>& reference) {
  if (estimate.size() != reference.size())
    throw std::invalid_argument(
        fmt::format("expected {} swaths (as in the reference), got {}", reference.size(), estimate.size()));
  for (size_t s = 0; s < estimate.size(); ++s)
    if (estimate[s].size() != reference[s].size())
      throw std::invalid_argument(fmt::format("swath {}: expected {} pings (as in the reference), got {}", s,
                                              reference[s].size(), estimate[s].size()));
}

AbsoluteTrajectoryError ComputeAbsoluteTrajectoryError(const std::vector<Trajectory>& estimate,
                                                       const std::vector<Trajectory>& reference) {
  CheckSameShape(estimate, reference);
  AbsoluteTrajectoryError ate;
  std::vector<double> errors;
  double sum_h = 0.0, sum_v = 0.0;
  double travelled = 0.0;
  const PingNav* previous = nullptr;
  for (size_t s = 0; s < estimate.size(); ++s)
    for (size_t p = 0; p < estimate[s].size(); ++p) {
      const PingNav& ref = reference[s][p];
      if (previous) travelled += (ref.position_m - previous->position_m).norm();
      previous = &ref;
      const Eigen::Vector3d d = estimate[s][p].position_m - ref.position_m;
      PingError e{static_cast<int>(s), static_cast<int>(p), travelled, d.norm(), d.head<2>().norm(), std::abs(d.z())};
      sum_h += e.horizontal_m * e.horizontal_m;
      sum_v += e.vertical_m * e.vertical_m;
      errors.push_back(e.error_m);
      ate.per_ping.push_back(e);
    }
  ate.error_m = SummarizeErrors(errors);
  if (!errors.empty()) {
    ate.horizontal_rmse_m = std::sqrt(sum_h / errors.size());
    ate.vertical_rmse_m = std::sqrt(sum_v / errors.size());
    ate.end_m = errors.back();
  }
  return ate;
}

ObservableTrajectoryError ComputeObservableTrajectoryError(const std::vector<Trajectory>& estimate,
                                                           const std::vector<Trajectory>& reference) {
  CheckSameShape(estimate, reference);
  ObservableTrajectoryError out;
  // Horizontal positions as complex numbers north + i east: a rotation by yaw theta (clockwise
  // from above) and a scale s is a multiplication by s e^{i theta}. The least-squares factor
  // about the first ping is c = sum conj(e_k) r_k / sum |e_k|^2 (e, r: offsets from the first ping).
  using Complex = std::complex<double>;
  auto horizontal = [](const PingNav& p) { return Complex(p.position_m.x(), p.position_m.y()); };
  const PingNav* first_estimate = nullptr;
  const PingNav* first_reference = nullptr;
  Complex numerator(0.0, 0.0);
  double denominator = 0.0;
  for (size_t s = 0; s < estimate.size(); ++s)
    for (size_t p = 0; p < estimate[s].size(); ++p) {
      if (!first_estimate) first_estimate = &estimate[s][p], first_reference = &reference[s][p];
      const Complex e = horizontal(estimate[s][p]) - horizontal(*first_estimate);
      const Complex r = horizontal(reference[s][p]) - horizontal(*first_reference);
      numerator += std::conj(e) * r;
      denominator += std::norm(e);
    }
  const Complex c = denominator > 0.0 ? numerator / denominator : Complex(1.0, 0.0);
  out.rotation_rad = std::arg(c);
  out.scale = std::abs(c);
  std::vector<Trajectory> aligned = estimate;
  for (size_t s = 0; s < aligned.size(); ++s)
    for (size_t p = 0; p < aligned[s].size(); ++p) {
      const Complex z = horizontal(*first_reference) + c * (horizontal(estimate[s][p]) - horizontal(*first_estimate));
      aligned[s][p].position_m.x() = z.real();
      aligned[s][p].position_m.y() = z.imag();
    }
  out.ate = ComputeAbsoluteTrajectoryError(aligned, reference);
  return out;
}

std::string RelativePoseErrorOptions::Check() const {
  if (!(segment_length_m > 0.0)) return "segment_length_m must be > 0";
  if (!(start_spacing_m > 0.0)) return "start_spacing_m must be > 0";
  return "";
}

RelativePoseError ComputeRelativePoseError(const std::vector<Trajectory>& estimate,
                                           const std::vector<Trajectory>& reference,
                                           const RelativePoseErrorOptions& options) {
  if (const std::string e = options.Check(); !e.empty()) throw std::invalid_argument("RPE options: " + e);
  CheckSameShape(estimate, reference);
  const Flattened ref = Flatten(reference);
  const Flattened est = Flatten(estimate);
  const size_t n = ref.travelled_m.size();
  std::vector<double> translation, rotation;
  size_t j = 0;
  double next_start = 0.0;
  for (size_t i = 0; i < n; ++i) {
    if (ref.travelled_m[i] < next_start - kTravelledSlackM) continue;
    next_start = ref.travelled_m[i] + options.start_spacing_m;
    // The segment's end: the first ping at least segment_length_m further (j only moves forward).
    j = std::max(j, i);
    while (j < n && ref.travelled_m[j] - ref.travelled_m[i] < options.segment_length_m - kTravelledSlackM) ++j;
    if (j >= n) break;
    const Eigen::Isometry3d ref_i_from_j = ref.world_from_body[i].inverse() * ref.world_from_body[j];
    const Eigen::Isometry3d est_i_from_j = est.world_from_body[i].inverse() * est.world_from_body[j];
    const Eigen::Isometry3d error = ref_i_from_j.inverse() * est_i_from_j;
    translation.push_back(error.translation().norm());
    rotation.push_back(Eigen::AngleAxisd(error.linear()).angle());
  }
  RelativePoseError rpe;
  rpe.translation_m = SummarizeErrors(translation);
  rpe.rotation_rad = SummarizeErrors(rotation);
  rpe.segment_length_m = options.segment_length_m;
  rpe.mean_percent = 100.0 * rpe.translation_m.mean / options.segment_length_m;
  return rpe;
}

}  // namespace sss::eval
