#include "io_test_util.h"

#include <unistd.h>

#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

namespace sss::io::testing {
namespace fs = std::filesystem;

ScratchDir::ScratchDir() {
  static std::atomic<int> counter{0};
  path_ = fs::temp_directory_path() /
          ("sss_io_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

namespace {

PingNav RandomNav(std::mt19937& rng, double time_s) {
  std::uniform_real_distribution<double> uniform(-1000.0, 1000.0);
  PingNav nav;
  nav.time_s = time_s;
  nav.position_m = {uniform(rng), uniform(rng), uniform(rng) * 1e-3};
  nav.rpy_rad = {uniform(rng) * 1e-3, -1e-300, uniform(rng) * 3e-3};
  nav.altitude_m = uniform(rng) / 7.0;
  nav.speed_mps = -0.0;
  return nav;
}

cv::Mat_<float> RandomImage(std::mt19937& rng, int rows, int cols) {
  std::normal_distribution<float> normal(0.0f, 100.0f);
  cv::Mat_<float> image(rows, cols);
  for (float& sample : image) sample = normal(rng);
  image(0, 0) = std::numeric_limits<float>::denorm_min();
  image(rows - 1, cols - 1) = -0.0f;
  return image;
}

}  // namespace

Survey MakeSyntheticSurvey(const SyntheticSurveyOptions& options) {
  std::mt19937 rng(options.seed);
  Survey survey;
  survey.name = "synthetic survey";
  survey.sonar.model = "test sonar";
  survey.sonar.frequency_hz = 455e3 + 0.1;
  survey.sonar.depression_angle_rad = -0.1;
  survey.sonar.max_range_m = 1.0 / 3.0;
  survey.sonar.bins_per_side = 4;
  survey.sonar.port_lever_arm_m = {0.1, -0.25, 1e-300};
  survey.sonar.starboard_lever_arm_m = {-0.0, 0.25, 123456789.123456789};
  const int pings[] = {3, 5};
  double time_s = 12.5;
  for (int k = 0; k < 2; ++k) {
    Swath swath;
    swath.name = k == 0 ? "line_01" : "line_02";
    swath.waterfall = RandomImage(rng, pings[k], survey.sonar.NumColumns());
    for (int i = 0; i < pings[k]; ++i) {
      swath.nav.push_back(RandomNav(rng, time_s));
      time_s += 0.1;
    }
    survey.swaths.push_back(swath);
  }
  if (options.with_origin) survey.origin = GeodeticOrigin{59.123456789012345, -10.5, -0.0};
  if (options.with_bathymetry) {
    BathymetryGrid grid;
    grid.origin_north_m = -150.25;
    grid.origin_east_m = 1e-17;
    grid.cell_size_m = 0.1;
    grid.depth_m = RandomImage(rng, 3, 4);
    survey.bathymetry = grid;
  }
  if (options.with_truth) {
    GroundTruth truth;
    for (const Swath& swath : survey.swaths) {
      Trajectory trajectory;
      for (const PingNav& nav : swath.nav) trajectory.push_back(RandomNav(rng, nav.time_s + 1e-9));
      truth.trajectory.push_back(trajectory);
    }
    truth.correspondences = {
        {0, 0.0, 0.5, 1, 4.25, 7.5, {1.0, -2.0, 30.0}},
        {1, -0.5, -0.5, 0, 2.5, 3.333333333333333, {-1e-300, 0.1, 0.2}},
        {0, 1.0, 7.0, 0, 2.0, 0.0, {123456789.123456789, -0.0, 5e-324}},
    };
    survey.truth = truth;
  }
  return survey;
}

namespace {

void ExpectNavEqual(const Trajectory& expected, const Trajectory& actual, const std::string& what) {
  ASSERT_EQ(expected.size(), actual.size()) << what;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(expected[i].time_s, actual[i].time_s) << what << " ping " << i;
    EXPECT_EQ(expected[i].position_m, actual[i].position_m) << what << " ping " << i;
    EXPECT_EQ(expected[i].rpy_rad, actual[i].rpy_rad) << what << " ping " << i;
    EXPECT_EQ(expected[i].altitude_m, actual[i].altitude_m) << what << " ping " << i;
    EXPECT_EQ(expected[i].speed_mps, actual[i].speed_mps) << what << " ping " << i;
  }
}

void ExpectImagesIdentical(const cv::Mat_<float>& expected, const cv::Mat_<float>& actual,
                           const std::string& what) {
  ASSERT_EQ(expected.rows, actual.rows) << what;
  ASSERT_EQ(expected.cols, actual.cols) << what;
  for (int row = 0; row < expected.rows; ++row) {
    EXPECT_EQ(0, std::memcmp(expected[row], actual[row], sizeof(float) * expected.cols))
        << what << " row " << row;
  }
}

}  // namespace

void ExpectSurveysEqual(const Survey& expected, const Survey& actual) {
  EXPECT_EQ(expected.name, actual.name);
  const SonarDescription& a = expected.sonar;
  const SonarDescription& b = actual.sonar;
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(a.frequency_hz, b.frequency_hz);
  EXPECT_EQ(a.horizontal_beam_width_rad, b.horizontal_beam_width_rad);
  EXPECT_EQ(a.vertical_beam_width_rad, b.vertical_beam_width_rad);
  EXPECT_EQ(a.depression_angle_rad, b.depression_angle_rad);
  EXPECT_EQ(a.max_range_m, b.max_range_m);
  EXPECT_EQ(a.bins_per_side, b.bins_per_side);
  EXPECT_EQ(a.sound_speed_mps, b.sound_speed_mps);
  EXPECT_EQ(a.ping_rate_hz, b.ping_rate_hz);
  EXPECT_EQ(a.port_lever_arm_m, b.port_lever_arm_m);
  EXPECT_EQ(a.starboard_lever_arm_m, b.starboard_lever_arm_m);

  ASSERT_EQ(expected.origin.has_value(), actual.origin.has_value());
  if (expected.origin) {
    EXPECT_EQ(expected.origin->latitude_deg, actual.origin->latitude_deg);
    EXPECT_EQ(expected.origin->longitude_deg, actual.origin->longitude_deg);
    EXPECT_EQ(expected.origin->height_m, actual.origin->height_m);
  }
  ASSERT_EQ(expected.swaths.size(), actual.swaths.size());
  for (std::size_t k = 0; k < expected.swaths.size(); ++k) {
    EXPECT_EQ(expected.swaths[k].name, actual.swaths[k].name);
    ExpectImagesIdentical(expected.swaths[k].waterfall, actual.swaths[k].waterfall,
                          "waterfall " + std::to_string(k));
    ExpectNavEqual(expected.swaths[k].nav, actual.swaths[k].nav, "nav " + std::to_string(k));
  }
  ASSERT_EQ(expected.bathymetry.has_value(), actual.bathymetry.has_value());
  if (expected.bathymetry) {
    EXPECT_EQ(expected.bathymetry->origin_north_m, actual.bathymetry->origin_north_m);
    EXPECT_EQ(expected.bathymetry->origin_east_m, actual.bathymetry->origin_east_m);
    EXPECT_EQ(expected.bathymetry->cell_size_m, actual.bathymetry->cell_size_m);
    ExpectImagesIdentical(expected.bathymetry->depth_m, actual.bathymetry->depth_m, "bathymetry");
  }
  ASSERT_EQ(expected.truth.has_value(), actual.truth.has_value());
  if (expected.truth) {
    ASSERT_EQ(expected.truth->trajectory.size(), actual.truth->trajectory.size());
    for (std::size_t k = 0; k < expected.truth->trajectory.size(); ++k) {
      ExpectNavEqual(expected.truth->trajectory[k], actual.truth->trajectory[k],
                     "truth " + std::to_string(k));
    }
    const auto& ce = expected.truth->correspondences;
    const auto& ca = actual.truth->correspondences;
    ASSERT_EQ(ce.size(), ca.size());
    for (std::size_t i = 0; i < ce.size(); ++i) {
      EXPECT_EQ(ce[i].swath_a, ca[i].swath_a) << i;
      EXPECT_EQ(ce[i].ping_a, ca[i].ping_a) << i;
      EXPECT_EQ(ce[i].bin_a, ca[i].bin_a) << i;
      EXPECT_EQ(ce[i].swath_b, ca[i].swath_b) << i;
      EXPECT_EQ(ce[i].ping_b, ca[i].ping_b) << i;
      EXPECT_EQ(ce[i].bin_b, ca[i].bin_b) << i;
      EXPECT_EQ(ce[i].point_world_m, ca[i].point_world_m) << i;
    }
  }
}

::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

std::string ReadText(const fs::path& path) {
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream content;
  content << stream.rdbuf();
  return content.str();
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream stream(path, std::ios::binary | std::ios::trunc);
  stream << text;
}

}  // namespace sss::io::testing
