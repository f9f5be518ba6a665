#include "sss/sim/imaging.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sss/core/parallel.h"
#include "sss/sim/random.h"

namespace sss::sim {
namespace {

constexpr double kFourLn2 = 2.772588722239781;

double BeamPattern(double depression_rad, const SonarDescription& sonar, double sidelobe) {
  const double x = (depression_rad - sonar.depression_angle_rad) / sonar.vertical_beam_width_rad;
  return std::max(sidelobe, std::exp(-kFourLn2 * x * x));
}

// Net two-way range dependence after the sonar's time-varied gain, 1 at the reference range.
double RangeGain(double range_m, const ImagingOptions& o) {
  const double ratio = range_m / o.reference_range_m;
  const double residual_absorption_db =
      2.0 * o.absorption_db_per_m * (1.0 - o.tvg_absorption_share) * (range_m - o.reference_range_m);
  return std::pow(ratio, o.tvg_spreading_exponent - o.spreading_exponent) *
         std::pow(10.0, -residual_absorption_db / 10.0);
}

// The TVG alone (applied to additive noise), 1 at the reference range.
double Tvg(double range_m, const ImagingOptions& o) {
  const double gain_db = 2.0 * o.absorption_db_per_m * o.tvg_absorption_share *
                         (range_m - o.reference_range_m);
  return std::pow(range_m / o.reference_range_m, o.tvg_spreading_exponent) *
         std::pow(10.0, gain_db / 10.0);
}

struct PlaneAxes {
  Eigen::Vector3d across;  // horizontal, in the across-track plane, towards the side
  Eigen::Vector3d down;    // in the plane, perpendicular to `across`, pointing down
  Eigen::Vector3d along;   // horizontal, forward
};

PlaneAxes AxesOf(const Eigen::Isometry3d& world_from_sensor, Side side) {
  const Eigen::Vector3d forward = world_from_sensor.linear().col(0);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  PlaneAxes axes;
  axes.across = (side == Side::kStarboard ? 1.0 : -1.0) * z.cross(forward).normalized();
  axes.down = (z - z.dot(forward) * forward).normalized();
  axes.along = (forward - forward.dot(z) * z).normalized();
  return axes;
}

}  // namespace

std::vector<double> RenderPingSide(const Seabed& seabed, const Eigen::Isometry3d& world_from_sensor,
                                   Side side, const SonarDescription& sonar,
                                   const ImagingOptions& o) {
  const int bins = sonar.bins_per_side;
  const double bin_size = sonar.BinSizeM();
  std::vector<double> sum(bins, 0.0), weight(bins, 0.0);
  const BathymetryGrid& grid = seabed.bathymetry;
  const Eigen::Vector3d sensor = world_from_sensor.translation();
  const PlaneAxes axes = AxesOf(world_from_sensor, side);
  const int rays = std::max(o.along_track_rays, 1);
  const double min_step = 0.02 * bin_size;

  for (int k = 0; k < rays; ++k) {
    const double phi = rays == 1 ? 0.0
                                 : sonar.horizontal_beam_width_rad * (static_cast<double>(k) / (rays - 1) - 0.5);
    const double phi_x = phi / sonar.horizontal_beam_width_rad;
    const double ray_weight = std::exp(-kFourLn2 * phi_x * phi_x);
    const double tan_phi = std::tan(phi);
    double min_depression = std::numeric_limits<double>::infinity();
    double previous_range = -1.0;
    double step = o.max_ground_step_m;
    for (double a = 0.5 * min_step; a < sonar.max_range_m; a += step) {
      // The seabed point of the across-track plane at horizontal distance a from the sensor.
      double b = (grid.DepthAt(sensor.x() + a * axes.across.x(), sensor.y() + a * axes.across.y()) -
                  sensor.z()) / axes.down.z();
      Eigen::Vector3d p;
      for (int it = 0; it < 2; ++it) {
        p = sensor + a * axes.across + b * axes.down;
        b = (grid.DepthAt(p.x(), p.y()) - sensor.z()) / axes.down.z();
      }
      p = sensor + a * axes.across + b * axes.down;
      if (phi != 0.0) p += (p - sensor).norm() * tan_phi * axes.along;
      p.z() = grid.DepthAt(p.x(), p.y());
      const Eigen::Vector3d ray = p - sensor;
      const double range = ray.norm();
      if (range >= sonar.max_range_m) break;
      const double depression = std::asin(std::clamp(ray.z() / range, -1.0, 1.0));
      // Acoustic shadow: a nearer sample already seen at a smaller depression angle hides this one.
      const bool visible = depression <= min_depression;
      min_depression = std::min(min_depression, depression);

      double intensity = 0.0;
      const Eigen::Vector2d gradient = grid.GradientAt(p.x(), p.y());
      // Seabed surface length per unit of horizontal step: steep faces hold more area.
      const double slope_across =
          gradient.x() * axes.across.x() + gradient.y() * axes.across.y();
      const double surface_factor = std::sqrt(1.0 + slope_across * slope_across);
      if (visible) {
        const Eigen::Vector3d up_normal =
            Eigen::Vector3d(gradient.x(), gradient.y(), -1.0).normalized();
        const double cos_incidence = -ray.dot(up_normal) / range;
        if (cos_incidence > 0.0)
          intensity = seabed.ReflectivityAt(p.x(), p.y()) * cos_incidence * cos_incidence *
                      BeamPattern(depression, sonar, o.sidelobe_level);
      }
      const int bin = static_cast<int>(range / bin_size);
      const double w = step * surface_factor * ray_weight;
      if (bin < bins) {
        sum[bin] += w * intensity;
        weight[bin] += w;
      }
      // Next step: about `ground_samples_per_bin` samples per slant-range bin.
      if (previous_range >= 0.0) {
        const double range_rate = std::abs(range - previous_range) / step;
        step = std::clamp(bin_size / (o.ground_samples_per_bin * std::max(range_rate, 1e-3)),
                          min_step, o.max_ground_step_m);
      }
      previous_range = range;
    }
  }
  std::vector<double> out(bins, 0.0);
  for (int k = 0; k < bins; ++k)
    if (weight[k] > 0.0) out[k] = sum[k] / weight[k] * RangeGain((k + 0.5) * bin_size, o);
  return out;
}

cv::Mat_<float> RenderWaterfall(const Seabed& seabed, const Trajectory& truth,
                                const SonarDescription& sonar, const ImagingOptions& o,
                                uint64_t seed, int swath, int threads, int* glitch_pings) {
  const int n = sonar.bins_per_side;
  const double bin_size = sonar.BinSizeM();
  cv::Mat_<float> waterfall(static_cast<int>(truth.size()), 2 * n, 0.0f);
  std::vector<char> glitched(truth.size(), 0);
  // Additive noise follows the TVG: weak in the water column, strongest at max range.
  std::vector<double> noise_shape(n);
  for (int k = 0; k < n; ++k)
    noise_shape[k] = std::max(o.tvg_floor, Tvg((k + 0.5) * bin_size, o) / Tvg(sonar.max_range_m, o));

  ParallelFor(0, static_cast<int>(truth.size()), [&](int ping) {
    Rng rng(HashSeed(seed, {swath, ping}));
    const Eigen::Isometry3d body = truth[ping].WorldFromBody();
    // Reference for the noise level: a unit-reflectivity flat seabed at max range.
    const double altitude = std::max(truth[ping].altitude_m, 0.1);
    const double far_sin = std::min(altitude / sonar.max_range_m, 1.0);
    const double far_signal = far_sin * far_sin *
                              BeamPattern(std::asin(far_sin), sonar, o.sidelobe_level) *
                              RangeGain(sonar.max_range_m, o);
    const double glitch = rng.Uniform() < o.glitch_probability ? o.glitch_gain * rng.Uniform(0.7, 1.3) : 1.0;
    glitched[ping] = glitch > 1.0;
    for (Side side : {Side::kPort, Side::kStarboard}) {
      Eigen::Isometry3d sensor = body;
      sensor.translation() += body.linear() * sonar.LeverArm(side);
      const std::vector<double> mean = RenderPingSide(seabed, sensor, side, sonar, o);
      for (int k = 0; k < n; ++k) {
        double speckle = 1.0;
        if (o.speckle == SpeckleModel::kGamma) {
          speckle = 0.0;
          for (int look = 0; look < o.speckle_looks; ++look) speckle += rng.Exponential();
          speckle /= o.speckle_looks;
        }
        double value = mean[k] * speckle;
        if (o.noise_level > 0.0) value += o.noise_level * far_signal * noise_shape[k] * rng.Exponential();
        // The transmit pulse saturates the first bins (the bright line at nadir in real data).
        if (k < o.transmit_pulse_bins) value += o.transmit_pulse_level;
        const int column = sonar.SlantAxis().ColumnOfBin(k, side);
        waterfall(ping, column) = static_cast<float>(value * glitch);
      }
    }
  }, threads, 4);
  if (glitch_pings) *glitch_pings = static_cast<int>(std::count(glitched.begin(), glitched.end(), 1));
  return waterfall;
}

}  // namespace sss::sim
