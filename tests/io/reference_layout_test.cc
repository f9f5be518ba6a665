// Import of the paper's reference-code layout from small layouts written here with
// cv::FileStorage: conventions (a known pose in, our pose out), the ground -> slant resampling,
// the geometry of annotated pixels, and one-line errors for malformed files.
#include "sss/io/reference_layout.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "sss/image/georeference.h"
#include "sss/io/survey_io.h"

namespace sss::io {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

constexpr int kPings = 30;
constexpr int kColumns = 40;  // 20 per side
// Ground range of side column k: 2 + k m.
double GroundRange(int k) { return 2.0 + k; }

// One line of the layout to write.
struct LineSpec {
  std::string name;
  double altitude_m;
  // Pose of ping i in the layout's convention: roll, pitch, yaw, x, y, z (z up).
  std::array<double, 6> (*pose)(int i);
  cv::Mat annotations;  // K x 7, or empty
};

std::array<double, 6> PoseLine0(int i) { return {0.1, -0.05, 0.3, 5.0 + i, -2.0, -12.0}; }
std::array<double, 6> PoseLine1(int i) { return {0.0, 0.0, -1.2, 40.0, 3.0 + 0.5 * i, -11.0}; }

void WriteMatrix(const fs::path& path, const char* field, const cv::Mat& m) {
  cv::FileStorage storage(path.string(), cv::FileStorage::WRITE);
  storage << field << m;
}

void WriteLines(const fs::path& path, const std::vector<double>& values) {
  std::ofstream out(path);
  out.precision(17);
  for (const double v : values) out << v << "\n";
}

fs::path WriteLayout(const std::vector<LineSpec>& lines) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() /
                       (std::string("sss_reflayout_") + info->name() + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  for (const char* folder : {"image", "pose", "altitude", "groundrange", "annotation"}) {
    fs::create_directories(dir / folder);
  }
  for (const LineSpec& line : lines) {
    cv::Mat image(kPings, kColumns, CV_64F);
    cv::Mat pose(kPings, 6, CV_64F);
    for (int r = 0; r < kPings; ++r) {
      for (int c = 0; c < kColumns; ++c) image.at<double>(r, c) = 1.0 + c;
      const std::array<double, 6> p = line.pose(r);
      for (int j = 0; j < 6; ++j) pose.at<double>(r, j) = p[j];
    }
    WriteMatrix(dir / "image" / (line.name + ".xml"), "ct_img", image);
    WriteMatrix(dir / "pose" / (line.name + ".xml"), "auv_pose", pose);
    WriteLines(dir / "altitude" / (line.name + ".txt"), std::vector<double>(kPings, line.altitude_m));
    std::vector<double> ground;
    for (int k = 0; k < kColumns / 2; ++k) ground.push_back(GroundRange(k));
    WriteLines(dir / "groundrange" / (line.name + ".txt"), ground);
    if (!line.annotations.empty()) {
      WriteMatrix(dir / "annotation" / (line.name + ".xml"), "anno_kps", line.annotations);
    }
  }
  return dir;
}

cv::Mat Annotations(const std::vector<std::array<int, 7>>& rows) {
  cv::Mat m(static_cast<int>(rows.size()), 7, CV_32S);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < 7; ++c) m.at<int>(r, c) = rows[r][c];
  return m;
}

std::vector<LineSpec> TwoLines() {
  return {{"line_00", 10.0, &PoseLine0, Annotations({{0, 1, 10, 25, 12, 5, 1850000}})},
          {"line_01", 8.0, &PoseLine1, cv::Mat()}};
}

TEST(ReferenceLayoutTest, ConvertsPosesToNedAndTheImagesToSlantRange) {
  const ReferenceLayoutImport layout = ReadReferenceLayout(WriteLayout(TwoLines()));
  const Survey& survey = layout.survey;
  ASSERT_EQ(survey.swaths.size(), 2u);
  EXPECT_EQ(survey.swaths[0].name, "line_00");
  EXPECT_EQ(survey.sonar.bins_per_side, 20);
  EXPECT_NEAR(survey.sonar.max_range_m, std::hypot(21.0, 10.0), 1e-12);
  EXPECT_FALSE(survey.origin.has_value());

  // The known pose (roll 0.1, pitch -0.05, yaw 0.3, x 12, y -2, z -12 up) in NED.
  const PingNav& nav = survey.swaths[0].nav[7];
  EXPECT_DOUBLE_EQ(nav.position_m.x(), 12.0);
  EXPECT_DOUBLE_EQ(nav.position_m.y(), -2.0);
  EXPECT_DOUBLE_EQ(nav.position_m.z(), 12.0);
  EXPECT_DOUBLE_EQ(nav.rpy_rad.x(), -0.1);
  EXPECT_DOUBLE_EQ(nav.rpy_rad.y(), 0.05);
  EXPECT_DOUBLE_EQ(nav.rpy_rad.z(), 0.3);
  EXPECT_DOUBLE_EQ(nav.altitude_m, 10.0);
  EXPECT_DOUBLE_EQ(nav.time_s, 7 / 4.0);  // 4 Hz
  EXPECT_DOUBLE_EQ(nav.speed_mps, 4.0);   // 1 m per ping
  EXPECT_DOUBLE_EQ(survey.swaths[1].nav[0].time_s, 29 / 4.0 + 60.0);  // after the line gap
  EXPECT_DOUBLE_EQ(survey.swaths[1].nav[0].speed_mps, 2.0);

  // Slant bin b of line 0 lies at ground range sqrt(r^2 - 10^2), r = (b + 0.5) * bin size: on
  // the table g_k = 2 + k it shows ct_img column 20 + k (value 21 + k) on starboard and 19 - k
  // (value 20 - k) on port, linear between columns.
  const cv::Mat_<float>& waterfall = survey.swaths[0].waterfall;
  const double bin_m = survey.sonar.BinSizeM();
  int checked = 0;
  for (int b = 0; b < 20; ++b) {
    const double r = (b + 0.5) * bin_m;
    const int port = 19 - b;
    const int starboard = 20 + b;
    if (r <= 10.0 || std::sqrt(r * r - 100.0) < 2.0) {
      if (r <= 10.0) {
        EXPECT_EQ(waterfall(3, starboard), 0.0f) << b;
      }
      continue;
    }
    const double k = std::sqrt(r * r - 100.0) - 2.0;
    EXPECT_NEAR(waterfall(3, starboard), 21.0 + k, 1e-4) << b;
    EXPECT_NEAR(waterfall(3, port), 20.0 - k, 1e-4) << b;
    ++checked;
  }
  EXPECT_GE(checked, 8);

  // The survey is a valid survey folder.
  const fs::path out = fs::temp_directory_path() / ("sss_reflayout_survey_" + std::to_string(::getpid()));
  WriteSurvey(survey, out);
  EXPECT_EQ(ReadSurvey(out).NumPings(), 2 * kPings);
  fs::remove_all(out);
}

TEST(ReferenceLayoutTest, AnnotatedPixelsLandWhereTheReferenceGeometryPutsThem) {
  const ReferenceLayoutImport layout = ReadReferenceLayout(WriteLayout(TwoLines()));
  ASSERT_EQ(layout.annotations.size(), 1u);
  const ReferenceAnnotation& a = layout.annotations[0];
  EXPECT_EQ(a.swath_a, 0);
  EXPECT_EQ(a.swath_b, 1);
  EXPECT_EQ(a.ping_a, 10.0);
  EXPECT_EQ(a.ping_b, 12.0);
  EXPECT_DOUBLE_EQ(a.prior_depth_m, 18.5);
  const SonarDescription& sonar = layout.survey.sonar;
  // Source: starboard column 25 = side column 5, ground 7 m, altitude 10 m.
  EXPECT_NEAR(sonar.SlantRangeOfColumn(a.bin_a), std::hypot(7.0, 10.0), 1e-9);
  EXPECT_EQ(sonar.SideOfColumn(a.bin_a), Side::kStarboard);
  // Target: port column 5 = side column 14, ground 16 m, altitude 8 m.
  EXPECT_NEAR(sonar.SlantRangeOfColumn(a.bin_b), std::hypot(16.0, 8.0), 1e-9);
  EXPECT_EQ(sonar.SideOfColumn(a.bin_b), Side::kPort);

  // Line 1 (level): our flat-seabed geometry puts the target pixel where the reference code
  // does: (x, y) + ground * (cos, sin)(yaw - pi/2) for port, at depth 11 + altitude 8 m.
  const image::SwathGeoreference georef(layout.survey.swaths[1].nav, sonar, sonar.SlantAxis(),
                                        image::SeabedModel::kFlat);
  const std::optional<Eigen::Vector3d> world = georef.WorldOfRawPixel(a.ping_b, a.bin_b);
  ASSERT_TRUE(world.has_value());
  const std::array<double, 6> p = PoseLine1(12);
  EXPECT_NEAR(world->x(), p[3] + 16.0 * std::cos(p[2] - kPi / 2), 1e-6);
  EXPECT_NEAR(world->y(), p[4] + 16.0 * std::sin(p[2] - kPi / 2), 1e-6);
  EXPECT_NEAR(world->z(), 19.0, 1e-6);
  // And a starboard pixel of the same ping: column 33 = side column 13, ground 15 m.
  const double starboard_bin = sonar.ColumnOfSlantRange(std::hypot(15.0, 8.0), Side::kStarboard);
  const std::optional<Eigen::Vector3d> right = georef.WorldOfRawPixel(12, starboard_bin);
  ASSERT_TRUE(right.has_value());
  EXPECT_NEAR(right->x(), p[3] + 15.0 * std::cos(p[2] + kPi / 2), 1e-6);
  EXPECT_NEAR(right->y(), p[4] + 15.0 * std::sin(p[2] + kPi / 2), 1e-6);

  // annotations.csv round trip.
  const fs::path csv = fs::temp_directory_path() / ("sss_annotations_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(csv) << AnnotationsCsvText(layout.annotations);
  const std::vector<ReferenceAnnotation> back = ReadAnnotationsCsv(csv, 2);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].bin_a, a.bin_a);
  EXPECT_EQ(back[0].bin_b, a.bin_b);
  EXPECT_EQ(back[0].prior_depth_m, 18.5);
  const std::string message = sss::test::InputErrorMessage([&] { ReadAnnotationsCsv(csv, 1); });
  EXPECT_NE(message.find("line 2: unknown swath 1 (the survey has 1)"), std::string::npos) << message;
}

// The error of reading the layout after `damage` modified it.
std::string ErrorAfter(void (*damage)(const fs::path& dir)) {
  const fs::path dir = WriteLayout(TwoLines());
  damage(dir);
  const std::string message = sss::test::InputErrorMessage([&] { ReadReferenceLayout(dir); });
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  return message;
}

TEST(ReferenceLayoutTest, MalformedFilesGiveOneLineErrorsNamingFileAndField) {
  std::string m = ErrorAfter([](const fs::path& dir) {
    WriteMatrix(dir / "pose" / "line_00.xml", "auv_pose", cv::Mat(kPings, 5, CV_64F, 0.0));
  });
  EXPECT_NE(m.find("pose/line_00.xml: auv_pose: expected 30 x 6 (roll, pitch, yaw, x, y, z; 30 = "
                   "the rows of line_00.xml), got 30 x 5"),
            std::string::npos)
      << m;
  m = ErrorAfter([](const fs::path& dir) {
    std::ofstream(dir / "image" / "line_01.xml") << "<?xml version=\"1.0\"?>\n<opencv_storage>\n<ct_img type_id=";
  });
  EXPECT_NE(m.find("image/line_01.xml: ct_img: the element is not closed (truncated file?)"),
            std::string::npos)
      << m;
  m = ErrorAfter([](const fs::path& dir) {
    cv::Mat pose(kPings, 6, CV_64F, 1.0);
    pose.at<double>(4, 2) = std::nan("");
    WriteMatrix(dir / "pose" / "line_01.xml", "auv_pose", pose);
  });
  EXPECT_NE(m.find("pose/line_01.xml: auv_pose: <data> value 26 (row 4): expected a finite "
                   "number, got '.Nan'"),
            std::string::npos)
      << m;
  m = ErrorAfter([](const fs::path& dir) {
    WriteMatrix(dir / "image" / "line_01.xml", "img", cv::Mat(kPings, kColumns, CV_64F, 1.0));
  });
  EXPECT_NE(m.find("image/line_01.xml: ct_img: missing field"), std::string::npos) << m;
  m = ErrorAfter([](const fs::path& dir) {
    std::ofstream(dir / "altitude" / "line_00.txt") << "10\n10\nabc\n";
  });
  EXPECT_NE(m.find("altitude/line_00.txt: line 3: expected one finite number, got 'abc'"),
            std::string::npos)
      << m;
  m = ErrorAfter([](const fs::path& dir) {
    std::ofstream(dir / "groundrange" / "line_01.txt") << "1\n2\n2\n";
  });
  EXPECT_NE(m.find("groundrange/line_01.txt: expected one ground range per column of a side of "
                   "line_01.xml (20 values), got 3"),
            std::string::npos)
      << m;
  m = ErrorAfter([](const fs::path& dir) {
    WriteMatrix(dir / "annotation" / "line_00.xml", "anno_kps",
                Annotations({{0, 1, 10, 25, 12, 5, 0}, {0, 1, 40, 25, 12, 5, 0}}));
  });
  EXPECT_NE(m.find("annotation/line_00.xml: anno_kps row 1: source pixel (row 40, column 25) is "
                   "outside line_00's 30 x 40 ct_img"),
            std::string::npos)
      << m;
  m = ErrorAfter([](const fs::path& dir) { fs::remove_all(dir / "groundrange"); });
  EXPECT_NE(m.find("groundrange: missing folder"), std::string::npos) << m;
  m = ErrorAfter([](const fs::path& dir) { fs::remove(dir / "pose" / "line_01.xml"); });
  EXPECT_NE(m.find("pose: expected 2 files (one per file in image/), got 1"), std::string::npos) << m;
}

TEST(ReferenceLayoutTest, TruncatedOrCorruptedMatricesAreErrorsNeverCrashes) {
  const fs::path dir = WriteLayout(TwoLines());
  const fs::path image = dir / "image" / "line_00.xml";
  std::ifstream in(image, std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Every cut before the end of the matrix element is refused; cuts after it (in the closing
  // </opencv_storage>) lose nothing and are read.
  const std::size_t complete = good.find("</ct_img>") + std::string("</ct_img>").size();
  int errors = 0, expected_errors = 0;
  for (std::size_t cut = 0; cut < good.size(); cut += 37) {
    expected_errors += cut < complete ? 1 : 0;
    std::ofstream(image, std::ios::binary | std::ios::trunc) << good.substr(0, cut);
    try {
      ReadReferenceLayout(dir);
    } catch (const InputError&) {
      ++errors;
    }
  }
  EXPECT_GT(expected_errors, 100);
  EXPECT_EQ(errors, expected_errors);
  std::ofstream(image, std::ios::binary | std::ios::trunc) << good;
  EXPECT_EQ(ReadReferenceLayout(dir).survey.swaths.size(), 2u);
}

}  // namespace
}  // namespace sss::io
