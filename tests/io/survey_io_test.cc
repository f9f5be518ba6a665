#include "sss/io/survey_io.h"

#include <gtest/gtest.h>

#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "io_test_util.h"
#include "sss/io/correspondences_csv.h"
#include "sss/io/trajectory_csv.h"

namespace sss::io {
namespace {

namespace fs = std::filesystem;
using testing::Contains;
using testing::InputErrorMessage;

std::vector<Trajectory> Navigation(const Survey& survey) {
  std::vector<Trajectory> navigation;
  for (const Swath& swath : survey.swaths) navigation.push_back(swath.nav);
  return navigation;
}

TEST(SurveyIoTest, RoundTripIsExactWithAllParts) {
  const testing::ScratchDir scratch;
  const Survey survey = testing::MakeSyntheticSurvey();
  WriteSurvey(survey, scratch.path() / "survey",
              {.extra_text_files = {{"simulation.yaml", "a: 1\n"}, {"notes/readme.txt", "hi"}}});
  EXPECT_TRUE(fs::is_regular_file(scratch.path() / "survey/waterfalls/line_01.tif"));
  EXPECT_TRUE(fs::is_regular_file(scratch.path() / "survey/truth/bathymetry.tif"));
  EXPECT_EQ(testing::ReadText(scratch.path() / "survey/simulation.yaml"), "a: 1\n");
  EXPECT_EQ(testing::ReadText(scratch.path() / "survey/notes/readme.txt"), "hi");
  testing::ExpectSurveysEqual(survey, ReadSurvey(scratch.path() / "survey"));
}

TEST(SurveyIoTest, RoundTripIsExactWithoutOptionalParts) {
  const testing::ScratchDir scratch;
  const Survey survey = testing::MakeSyntheticSurvey(
      {.with_origin = false, .with_bathymetry = false, .with_truth = false, .seed = 11});
  WriteSurvey(survey, scratch.path() / "survey");
  EXPECT_FALSE(fs::exists(scratch.path() / "survey/truth"));
  const nlohmann::json json =
      nlohmann::json::parse(testing::ReadText(scratch.path() / "survey/survey.json"));
  EXPECT_FALSE(json.contains("origin"));
  EXPECT_FALSE(json.contains("bathymetry"));
  EXPECT_FALSE(json.contains("truth"));
  EXPECT_EQ(json["format"], "sss-slam-survey");
  EXPECT_EQ(json["swaths"][1]["waterfall"], "waterfalls/line_02.tif");
  EXPECT_EQ(json["swaths"][1]["pings"], 5);
  testing::ExpectSurveysEqual(survey, ReadSurvey(scratch.path() / "survey"));
}

TEST(SurveyIoTest, RoundTripWithTruthButNoBathymetry) {
  const testing::ScratchDir scratch;
  const Survey survey = testing::MakeSyntheticSurvey({.with_bathymetry = false});
  WriteSurvey(survey, scratch.path() / "s/");
  testing::ExpectSurveysEqual(survey, ReadSurvey(scratch.path() / "s"));
}

TEST(SurveyIoTest, ReplacesAnOldSurveyAndLeavesNoTemporaries) {
  const testing::ScratchDir scratch;
  const fs::path dir = scratch.path() / "survey";
  WriteSurvey(testing::MakeSyntheticSurvey(), dir, {.extra_text_files = {{"old.txt", "old"}}});
  const Survey newer =
      testing::MakeSyntheticSurvey({.with_bathymetry = false, .with_truth = false, .seed = 99});
  WriteSurvey(newer, dir);
  testing::ExpectSurveysEqual(newer, ReadSurvey(dir));
  EXPECT_FALSE(fs::exists(dir / "old.txt"));
  EXPECT_FALSE(fs::exists(dir / "truth"));
  std::vector<std::string> entries;
  for (const auto& entry : fs::directory_iterator(scratch.path())) {
    entries.push_back(entry.path().filename().string());
  }
  EXPECT_EQ(entries, std::vector<std::string>{"survey"});
}

TEST(SurveyIoTest, WritesIntoAnEmptyExistingFolder) {
  const testing::ScratchDir scratch;
  fs::create_directories(scratch.path() / "empty");
  const Survey survey = testing::MakeSyntheticSurvey();
  WriteSurvey(survey, scratch.path() / "empty");
  testing::ExpectSurveysEqual(survey, ReadSurvey(scratch.path() / "empty"));
}

TEST(SurveyIoTest, RefusesToOverwriteAFolderThatIsNotASurvey) {
  const testing::ScratchDir scratch;
  const fs::path dir = scratch.path() / "precious";
  fs::create_directories(dir);
  testing::WriteText(dir / "thesis.tex", "years of work");
  const std::string message =
      InputErrorMessage([&] { WriteSurvey(testing::MakeSyntheticSurvey(), dir); });
  EXPECT_TRUE(Contains(message, "precious"));
  EXPECT_TRUE(Contains(message, "not a survey"));
  EXPECT_EQ(testing::ReadText(dir / "thesis.tex"), "years of work");
  testing::WriteText(scratch.path() / "file", "x");
  EXPECT_TRUE(Contains(InputErrorMessage([&] {
                         WriteSurvey(testing::MakeSyntheticSurvey(), scratch.path() / "file");
                       }),
                       "not a folder"));
}

TEST(SurveyIoTest, InconsistentSurveyIsACallerBug) {
  const testing::ScratchDir scratch;
  Survey survey = testing::MakeSyntheticSurvey();
  survey.swaths[1].waterfall = cv::Mat_<float>(4, 8, 0.0f);
  EXPECT_THROW(WriteSurvey(survey, scratch.path() / "s"), std::invalid_argument);
  survey = testing::MakeSyntheticSurvey();
  survey.swaths[1].name = "line_01";
  EXPECT_THROW(WriteSurvey(survey, scratch.path() / "s"), std::invalid_argument);
  survey = testing::MakeSyntheticSurvey();
  survey.swaths[0].waterfall(1, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(WriteSurvey(survey, scratch.path() / "s"), std::invalid_argument);
  EXPECT_THROW(WriteSurvey(testing::MakeSyntheticSurvey(), scratch.path() / "s",
                           {.extra_text_files = {{"../escape.txt", ""}}}),
               std::invalid_argument);
  EXPECT_FALSE(fs::exists(scratch.path() / "s"));
}

// Each test starts from a valid survey folder and breaks one thing.
class SurveyReadErrorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    survey_ = testing::MakeSyntheticSurvey();
    WriteSurvey(survey_, dir_);
    json_ = nlohmann::json::parse(testing::ReadText(dir_ / "survey.json"));
  }
  // The survey.json as written, to break one key at a time.
  nlohmann::json Json() const { return json_; }
  void SetJson(const nlohmann::json& json) const {
    testing::WriteText(dir_ / "survey.json", json.dump(2));
  }
  std::string ReadError() const {
    return InputErrorMessage([&] { ReadSurvey(dir_); });
  }

  testing::ScratchDir scratch_;
  fs::path dir_ = scratch_.path() / "survey";
  Survey survey_;
  nlohmann::json json_;
};

TEST_F(SurveyReadErrorTest, MissingSurveyJson) {
  fs::remove(dir_ / "survey.json");
  EXPECT_TRUE(Contains(ReadError(), "survey/survey.json: missing file"));
}

TEST_F(SurveyReadErrorTest, MissingReferencedFiles) {
  fs::remove(dir_ / "waterfalls/line_02.tif");
  EXPECT_TRUE(Contains(ReadError(),
                       "waterfalls/line_02.tif: missing file (referenced by "
                       "survey.json swaths[1].waterfall)"));
  WriteSurvey(survey_, dir_);
  fs::remove(dir_ / "navigation.csv");
  EXPECT_TRUE(Contains(ReadError(), "navigation.csv: missing file"));
  WriteSurvey(survey_, dir_);
  fs::remove(dir_ / "truth/correspondences.csv");
  EXPECT_TRUE(Contains(ReadError(), "truth/correspondences.csv: missing file"));
  WriteSurvey(survey_, dir_);
  fs::remove(dir_ / "truth/bathymetry.tif");
  EXPECT_TRUE(Contains(ReadError(), "truth/bathymetry.tif: missing file"));
}

TEST_F(SurveyReadErrorTest, BadJsonNamesTheBytePosition) {
  testing::WriteText(dir_ / "survey.json", "{\"format\": \"sss-slam-survey\",,}");
  const std::string message = ReadError();
  EXPECT_TRUE(Contains(message, "survey.json: byte 30: invalid JSON"));
}

TEST_F(SurveyReadErrorTest, WrongTypesAndMissingKeys) {
  nlohmann::json json = Json();
  json["sonar"]["bins_per_side"] = "many";
  SetJson(json);
  EXPECT_TRUE(
      Contains(ReadError(), "survey.json: sonar.bins_per_side: expected a positive integer"));
  json = Json();
  json["sonar"]["bins_per_side"] = 0;
  SetJson(json);
  EXPECT_TRUE(
      Contains(ReadError(), "survey.json: sonar.bins_per_side: expected a positive integer"));
  json["sonar"]["bins_per_side"] = 4;
  json["sonar"].erase("max_range_m");
  SetJson(json);
  EXPECT_TRUE(Contains(ReadError(), "survey.json: sonar.max_range_m: missing key"));
  json = Json();
  json["swaths"][1]["name"] = 3;
  SetJson(json);
  EXPECT_TRUE(Contains(ReadError(), "survey.json: swaths[1].name: expected a string"));
  json = Json();
  json["sonar"]["port_lever_arm_m"] = {1, 2};
  SetJson(json);
  EXPECT_TRUE(Contains(ReadError(), "survey.json: sonar.port_lever_arm_m: expected an array of 3"));
  json = Json();
  json["swaths"][0]["waterfall"] = "../elsewhere.tif";
  SetJson(json);
  EXPECT_TRUE(Contains(ReadError(), "survey.json: swaths[0].waterfall: expected a relative path"));
  json = Json();
  json["version"] = 2;
  SetJson(json);
  EXPECT_TRUE(Contains(ReadError(), "survey.json: version: unsupported version 2"));
  json = Json();
  json["format"] = "something-else";
  SetJson(json);
  EXPECT_TRUE(Contains(ReadError(), "survey.json: format: expected \"sss-slam-survey\""));
}

TEST_F(SurveyReadErrorTest, SonarCheckFailure) {
  nlohmann::json json = Json();
  json["sonar"]["frequency_hz"] = -1.0;
  SetJson(json);
  EXPECT_TRUE(Contains(ReadError(), "survey.json: sonar: frequency_hz: expected a number > 0"));
}

TEST_F(SurveyReadErrorTest, WaterfallWrongSizeOrType) {
  cv::imwrite((dir_ / "waterfalls/line_01.tif").string(), cv::Mat_<float>(3, 6, 1.0f));
  EXPECT_TRUE(Contains(ReadError(),
                       "waterfalls/line_01.tif: expected 8 columns (2 x bins_per_side), got 6"));
  cv::imwrite((dir_ / "waterfalls/line_01.tif").string(), cv::Mat_<float>(2, 8, 1.0f));
  EXPECT_TRUE(Contains(ReadError(),
                       "waterfalls/line_01.tif: expected 3 rows (one per ping in "
                       "navigation.csv), got 2"));
  cv::imwrite((dir_ / "waterfalls/line_01.tif").string(), cv::Mat_<std::uint8_t>(3, 8, 1));
  EXPECT_TRUE(Contains(
      ReadError(), "waterfalls/line_01.tif: expected a 1-channel 32-bit float TIFF, got CV_8UC1"));
  testing::WriteText(dir_ / "waterfalls/line_01.tif", "not a tiff");
  EXPECT_TRUE(Contains(ReadError(), "waterfalls/line_01.tif: cannot decode"));
}

TEST_F(SurveyReadErrorTest, NonFiniteWaterfallSample) {
  cv::Mat_<float> waterfall = survey_.swaths[1].waterfall.clone();
  waterfall(3, 5) = std::numeric_limits<float>::infinity();
  waterfall(4, 0) = std::numeric_limits<float>::quiet_NaN();
  cv::imwrite((dir_ / "waterfalls/line_02.tif").string(), waterfall);
  EXPECT_TRUE(Contains(ReadError(), "waterfalls/line_02.tif: ping 3, column 5: sample is inf"));
}

// The waterfalls are decoded in parallel: of two bad ones, the first swath's is reported, every time.
TEST_F(SurveyReadErrorTest, OfTwoBadWaterfallsTheFirstIsReported) {
  testing::WriteText(dir_ / "waterfalls/line_02.tif", "not a tiff");
  cv::imwrite((dir_ / "waterfalls/line_01.tif").string(), cv::Mat_<float>(3, 6, 1.0f));
  for (int k = 0; k < 5; ++k)
    EXPECT_TRUE(Contains(ReadError(), "waterfalls/line_01.tif: expected 8 columns (2 x bins_per_side), got 6"));
}

// Read without the waterfalls, a survey is the same but for them (the truth's correspondences
// still checked against their sizes), and ReadSurveyWaterfall gives each as ReadSurvey would; a bad
// waterfall is then found when it is read, with the same message.
TEST_F(SurveyReadErrorTest, WaterfallsReadOneAtATime) {
  const Survey whole = ReadSurvey(dir_);
  const Survey deferred = ReadSurvey(dir_, {.waterfalls = false});
  ASSERT_EQ(deferred.swaths.size(), whole.swaths.size());
  ASSERT_TRUE(deferred.truth);
  EXPECT_EQ(deferred.truth->correspondences.size(), whole.truth->correspondences.size());
  for (size_t s = 0; s < whole.swaths.size(); ++s) {
    EXPECT_TRUE(deferred.swaths[s].waterfall.empty());
    EXPECT_EQ(deferred.swaths[s].NumPings(), whole.swaths[s].NumPings());
    const cv::Mat_<float> one = ReadSurveyWaterfall(dir_, static_cast<int>(s));
    ASSERT_EQ(one.size(), whole.swaths[s].waterfall.size());
    EXPECT_EQ(cv::norm(one, whole.swaths[s].waterfall, cv::NORM_INF), 0.0);
  }
  cv::Mat_<float> waterfall = survey_.swaths[1].waterfall.clone();
  waterfall(3, 5) = std::numeric_limits<float>::infinity();
  cv::imwrite((dir_ / "waterfalls/line_02.tif").string(), waterfall);
  EXPECT_NO_THROW(ReadSurvey(dir_, {.waterfalls = false}));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { ReadSurveyWaterfall(dir_, 1); }),
                       "waterfalls/line_02.tif: ping 3, column 5: sample is inf"));
  EXPECT_NO_THROW(ReadSurveyWaterfall(dir_, 0));
  fs::remove(dir_ / "waterfalls/line_01.tif");  // a missing file is still found up front
  EXPECT_THROW(ReadSurvey(dir_, {.waterfalls = false}), InputError);
}

TEST_F(SurveyReadErrorTest, NavigationProblems) {
  std::vector<Trajectory> navigation = Navigation(survey_);
  navigation.push_back({PingNav{.time_s = 100.0}});
  WriteTrajectoryCsv(dir_ / "navigation.csv", navigation);
  // Header + 3 + 5 rows: the unknown swath's row is line 10.
  EXPECT_EQ(ReadError(),
            (dir_ / "navigation.csv").string() + ": line 10: unknown swath 2 (the survey has 2)");

  navigation = Navigation(survey_);
  navigation[1].pop_back();
  WriteTrajectoryCsv(dir_ / "navigation.csv", navigation);
  EXPECT_TRUE(Contains(ReadError(),
                       "survey.json: swaths[1].pings: 5 pings listed, but "
                       "navigation.csv has 4 for swath 1 ('line_02')"));

  navigation = Navigation(survey_);
  navigation[0][2].time_s = navigation[0][1].time_s;
  WriteTrajectoryCsv(dir_ / "navigation.csv", navigation);
  EXPECT_TRUE(Contains(ReadError(), "navigation.csv: line 4: time"));
  EXPECT_TRUE(Contains(ReadError(), "is not after the previous ping's"));

  navigation = Navigation(survey_);
  for (PingNav& nav : navigation[1]) nav.time_s -= 0.25;  // starts before swath 0 ended
  WriteTrajectoryCsv(dir_ / "navigation.csv", navigation);
  EXPECT_TRUE(Contains(ReadError(), "navigation.csv: line 5: swath 1 starts at"));

  navigation = Navigation(survey_);
  testing::WriteText(dir_ / "navigation.csv", "swath,ping,time,x,y,z,roll,pitch,yaw\n");
  EXPECT_TRUE(Contains(ReadError(), "navigation.csv: line 1: missing column 'altitude'"));
}

TEST_F(SurveyReadErrorTest, TruthTrajectoryPingCountMismatch) {
  std::vector<Trajectory> truth = survey_.truth->trajectory;
  truth[1].pop_back();
  WriteTrajectoryCsv(dir_ / "truth/trajectory.csv", truth);
  EXPECT_TRUE(Contains(ReadError(),
                       "truth/trajectory.csv: swath 1: 4 pings, but navigation.csv "
                       "has 5 for swath 1 ('line_02')"));
}

TEST_F(SurveyReadErrorTest, CorrespondenceProblems) {
  std::vector<Correspondence> correspondences = survey_.truth->correspondences;
  correspondences[1].swath_a = 2;
  WriteCorrespondencesCsv(dir_ / "truth/correspondences.csv", correspondences);
  EXPECT_TRUE(Contains(ReadError(),
                       "truth/correspondences.csv: line 3: column 'swath_a': "
                       "unknown swath 2 (the survey has 2)"));
  correspondences = survey_.truth->correspondences;
  correspondences[2].bin_b = 7.75;  // 8 columns: the last pixel ends at 7.5
  WriteCorrespondencesCsv(dir_ / "truth/correspondences.csv", correspondences);
  EXPECT_TRUE(Contains(ReadError(),
                       "truth/correspondences.csv: line 4: pixel (ping_b 2, bin_b "
                       "7.75) is outside swath 0's waterfall"));
  correspondences = survey_.truth->correspondences;
  correspondences[0].ping_b = 4.6;  // swath 1 has 5 pings: the last ends at 4.5
  WriteCorrespondencesCsv(dir_ / "truth/correspondences.csv", correspondences);
  EXPECT_TRUE(Contains(ReadError(), "truth/correspondences.csv: line 2: pixel (ping_b 4.6"));
}

TEST_F(SurveyReadErrorTest, BathymetryProblems) {
  cv::imwrite((dir_ / "truth/bathymetry.tif").string(), cv::Mat_<float>(4, 3, 1.0f));
  EXPECT_TRUE(Contains(ReadError(), "truth/bathymetry.tif: expected 3 rows x 4 cols"));
  cv::Mat_<float> depth(3, 4, 1.0f);
  depth(2, 1) = std::numeric_limits<float>::quiet_NaN();
  cv::imwrite((dir_ / "truth/bathymetry.tif").string(), depth);
  EXPECT_TRUE(Contains(ReadError(), "truth/bathymetry.tif: row 2, column 1: sample is nan"));
  nlohmann::json json = Json();
  json["bathymetry"]["cell_size_m"] = 0.0;
  SetJson(json);
  EXPECT_TRUE(
      Contains(ReadError(), "survey.json: bathymetry.cell_size_m: expected a positive number"));
}

}  // namespace
}  // namespace sss::io
