// Geometry of image formation on hand-built seabeds with known answers.
#include "sss/sim/imaging.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sss/sim/seabed.h"

namespace sss::sim {
namespace {

constexpr double kSeabedDepth = 30.0;

SonarDescription TestSonar() {
  SonarDescription sonar;
  sonar.max_range_m = 50.0;
  sonar.bins_per_side = 500;  // 0.1 m bins
  sonar.vertical_beam_width_rad = 1.2;
  return sonar;
}

ImagingOptions NoiseFree() {
  ImagingOptions o;
  o.speckle = SpeckleModel::kNone;
  o.noise_level = 0.0;
  o.glitch_probability = 0.0;
  o.transmit_pulse_bins = 0;
  o.along_track_rays = 1;
  return o;
}

Eigen::Isometry3d LevelSensorAt(double altitude_m) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // heading north, level
  pose.translation() = Eigen::Vector3d(0.0, 0.0, kSeabedDepth - altitude_m);
  return pose;
}

int FirstNonZero(const std::vector<double>& bins) {
  for (size_t k = 0; k < bins.size(); ++k)
    if (bins[k] > 0.0) return static_cast<int>(k);
  return -1;
}

TEST(ImagingTest, FirstBottomReturnIsAtTheAltitude) {
  const Seabed seabed = FlatSeabed({-80, 80, -80, 80}, 0.25, kSeabedDepth);
  const SonarDescription sonar = TestSonar();
  for (double altitude : {6.0, 12.3, 20.0}) {
    for (Side side : {Side::kPort, Side::kStarboard}) {
      const std::vector<double> bins =
          RenderPingSide(seabed, LevelSensorAt(altitude), side, sonar, NoiseFree());
      const int first = FirstNonZero(bins);
      // The bin holding slant range == altitude (bin k covers [k, k+1) * 0.1 m).
      EXPECT_EQ(first, static_cast<int>(altitude / sonar.BinSizeM())) << "altitude " << altitude;
    }
  }
}

TEST(ImagingTest, WaterColumnIsDarkAndSeabedBright) {
  const Seabed seabed = FlatSeabed({-80, 80, -80, 80}, 0.25, kSeabedDepth);
  const std::vector<double> bins =
      RenderPingSide(seabed, LevelSensorAt(10.0), Side::kStarboard, TestSonar(), NoiseFree());
  for (int k = 0; k < 99; ++k) EXPECT_EQ(bins[k], 0.0);
  for (int k = 101; k < 495; ++k) EXPECT_GT(bins[k], 0.0) << k;
}

TEST(ImagingTest, BoxCastsTheShadowTheGeometryPredicts) {
  // A box 1.5 m high whose far edge is 20 m starboard of the track; sensor 10 m above seabed.
  const double altitude = 10.0, height = 1.5, near_edge = 18.0, far_edge = 20.0;
  Seabed seabed = FlatSeabed({-80, 80, -80, 80}, 0.05, kSeabedDepth);
  AddBox(seabed, 0.0, 0.5 * (near_edge + far_edge), 6.0, far_edge - near_edge, height, 1.0);
  const SonarDescription sonar = TestSonar();
  const std::vector<double> bins =
      RenderPingSide(seabed, LevelSensorAt(altitude), Side::kStarboard, sonar, NoiseFree());

  // Shadow: from the box's far top edge to where the grazing ray over it meets the seabed.
  const double shadow_start = std::hypot(far_edge, altitude - height);
  const double shadow_ground_end = far_edge * altitude / (altitude - height);
  const double shadow_end = std::hypot(shadow_ground_end, altitude);
  // Longest run of dark bins beyond the box.
  int best_start = -1, best_length = 0;
  for (int k = static_cast<int>(15.0 / sonar.BinSizeM()), run = 0; k < sonar.bins_per_side; ++k) {
    run = bins[k] == 0.0 ? run + 1 : 0;
    if (run > best_length) {
      best_length = run;
      best_start = k - run + 1;
    }
  }
  const double measured_start = best_start * sonar.BinSizeM();
  const double measured_end = (best_start + best_length) * sonar.BinSizeM();
  EXPECT_NEAR(measured_start, shadow_start, 2 * sonar.BinSizeM());
  EXPECT_NEAR(measured_end, shadow_end, 2 * sonar.BinSizeM());
  EXPECT_NEAR(measured_end - measured_start, shadow_end - shadow_start, 2 * sonar.BinSizeM());
  // The box face towards the sonar returns more than the seabed just before it (it faces the
  // sonar: small incidence angle, and much surface per bin).
  double face = 0.0;
  for (int k = static_cast<int>(std::hypot(near_edge, altitude - height) / sonar.BinSizeM());
       k <= static_cast<int>(std::hypot(near_edge, altitude) / sonar.BinSizeM()); ++k)
    face = std::max(face, bins[k]);
  const int before_bin = static_cast<int>(std::hypot(near_edge - 2.0, altitude) / sonar.BinSizeM());
  EXPECT_GT(face, 2.0 * bins[before_bin]);
}

TEST(ImagingTest, IntensityFallsWithIncidenceOnAFlatSeabed) {
  // Lambertian: cos^2(incidence) = sin^2(depression); with the beam pattern and TVG flat
  // (wide beam, TVG exponent = loss exponent, no absorption) the ratio between two ranges is
  // the ratio of sin^2 of their depression angles.
  ImagingOptions o = NoiseFree();
  o.tvg_spreading_exponent = o.spreading_exponent;
  o.absorption_db_per_m = 0.0;
  SonarDescription sonar = TestSonar();
  sonar.vertical_beam_width_rad = 100.0;  // effectively omnidirectional
  const Seabed seabed = FlatSeabed({-80, 80, -80, 80}, 0.25, kSeabedDepth);
  const double altitude = 10.0;
  const std::vector<double> bins =
      RenderPingSide(seabed, LevelSensorAt(altitude), Side::kStarboard, sonar, o);
  for (double r : {15.0, 25.0, 45.0}) {
    const int k = static_cast<int>(r / sonar.BinSizeM());
    const double centre = (k + 0.5) * sonar.BinSizeM();
    const double expected = std::pow(altitude / centre, 2.0);
    EXPECT_NEAR(bins[k], expected, 0.02 * expected) << r;
  }
}

// A flat seabed whose only structure is the fine texture: as reflectivity (texture_contrast) or
// as relief (texture_relief_m).
Seabed TexturedSeabed(double contrast, double relief_m) {
  SeabedOptions o;
  o.cell_size_m = 0.1;
  o.base_depth_m = kSeabedDepth;
  o.slope_north = o.slope_east = 0.0;
  o.hill_amplitude_m = 0.0;
  o.rough_fraction = o.ripple_fraction = 0.0;
  o.sediment_contrast = 0.0;
  o.trawl_marks = 0;
  o.boulders_per_hectare = o.debris_per_hectare = 0.0;
  o.texture_contrast = contrast;
  o.texture_relief_m = relief_m;
  return GenerateSeabed(o, {-10, 10, -60, 60}, 7);
}

// The correlation of the seabed strip between two sonars 60 m apart, looking at it from opposite
// sides (east from east = -30, west from east = +30), over east in [-20, 20] (ground ranges
// 10-50 m at 10 m altitude), each profile divided by its own running mean (the incidence trend).
double OppositeViewCorrelation(const Seabed& seabed) {
  const SonarDescription sonar = TestSonar();
  const double altitude = 10.0;
  Eigen::Isometry3d west = LevelSensorAt(altitude), east = LevelSensorAt(altitude);
  west.translation().y() = -30.0;
  east.translation().y() = 30.0;
  const std::vector<double> from_west = RenderPingSide(seabed, west, Side::kStarboard, sonar, NoiseFree());
  const std::vector<double> from_east = RenderPingSide(seabed, east, Side::kPort, sonar, NoiseFree());
  // Intensity at a ground distance from the sensor, relative to the mean over +-1 m of range.
  auto relative_at = [&](const std::vector<double>& bins, double ground_m) {
    const double range = std::hypot(ground_m, altitude);
    const int k = static_cast<int>(range / sonar.BinSizeM());
    double mean = 0.0;
    for (int j = k - 10; j <= k + 10; ++j) mean += bins[j] / 21.0;
    return bins[k] / mean - 1.0;
  };
  std::vector<double> a, b;
  for (double e = -20.0; e <= 20.0; e += 0.1) {
    a.push_back(relative_at(from_west, e + 30.0));
    b.push_back(relative_at(from_east, 30.0 - e));
  }
  double ab = 0.0, aa = 0.0, bb = 0.0;
  for (size_t k = 0; k < a.size(); ++k) ab += a[k] * b[k], aa += a[k] * a[k], bb += b[k] * b[k];
  return ab / std::sqrt(aa * bb);
}

TEST(ImagingTest, FineReliefLooksDifferentFromEachSide) {
  // A reflectivity texture is the same pattern from both sides; relief is shaded by its slope
  // towards each sonar, i.e. with opposite signs (the view-dependent appearance of issue 11).
  // Measured: +0.56 and -0.45 (the bins' ground footprints differ between the two views).
  const double texture = OppositeViewCorrelation(TexturedSeabed(0.35, 0.0));
  const double relief = OppositeViewCorrelation(TexturedSeabed(0.0, 0.03));
  EXPECT_GT(texture, 0.4);
  EXPECT_LT(relief, -0.2);
}

}  // namespace
}  // namespace sss::sim
