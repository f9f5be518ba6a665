#include "sss/io/trajectory_csv.h"

#include <gtest/gtest.h>

#include "io_test_util.h"
#include "sss/io/correspondences_csv.h"

namespace sss::io {
namespace {

using testing::Contains;
using testing::InputErrorMessage;

std::vector<Trajectory> Parse(const std::string& text, const TrajectoryCsvOptions& options = {}) {
  return ParseTrajectoryCsv(CsvTable::Parse(text, "traj.csv"), options);
}

TEST(TrajectoryCsvTest, WriteReadRoundTripIsExact) {
  const testing::ScratchDir scratch;
  const Survey survey = testing::MakeSyntheticSurvey();
  const std::vector<Trajectory> written = {survey.swaths[0].nav, survey.swaths[1].nav};
  WriteTrajectoryCsv(scratch.path() / "t.csv", written);
  const std::vector<Trajectory> read = ReadTrajectoryCsv(
      scratch.path() / "t.csv", {.altitude_speed = AltitudeSpeedColumns::kRequired});
  ASSERT_EQ(read.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(read[k].size(), written[k].size());
    for (std::size_t i = 0; i < read[k].size(); ++i) {
      EXPECT_EQ(read[k][i].time_s, written[k][i].time_s);
      EXPECT_EQ(read[k][i].position_m, written[k][i].position_m);
      EXPECT_EQ(read[k][i].rpy_rad, written[k][i].rpy_rad);
      EXPECT_EQ(read[k][i].altitude_m, written[k][i].altitude_m);
      EXPECT_EQ(read[k][i].speed_mps, written[k][i].speed_mps);
    }
  }
  EXPECT_EQ(testing::ReadText(scratch.path() / "t.csv").substr(0, 52),
            "swath,ping,time,x,y,z,roll,pitch,yaw,altitude,speed\n");
}

TEST(TrajectoryCsvTest, EveryPingCsvReadsBackAsOneTrajectoryWithGraphColumns) {
  const testing::ScratchDir scratch;
  const Survey survey = testing::MakeSyntheticSurvey();
  Trajectory every = survey.swaths[0].nav;  // time increases through both swaths
  every.insert(every.end(), survey.swaths[1].nav.begin(), survey.swaths[1].nav.end());
  std::vector<PingIndex> graph(every.size());
  graph[0] = {0, 0};
  graph[2] = {1, 7};
  const std::filesystem::path path = scratch.path() / "trajectory_slam_all.csv";
  WriteEveryPingTrajectoryCsv(path, every, graph);
  const std::vector<Trajectory> read =
      ReadTrajectoryCsv(path, {.altitude_speed = AltitudeSpeedColumns::kRequired});
  ASSERT_EQ(read.size(), 1u);
  ASSERT_EQ(read[0].size(), every.size());
  for (std::size_t i = 0; i < every.size(); ++i) {
    EXPECT_EQ(read[0][i].time_s, every[i].time_s);
    EXPECT_EQ(read[0][i].position_m, every[i].position_m);
    EXPECT_EQ(read[0][i].rpy_rad, every[i].rpy_rad);
  }
  const CsvTable table = CsvTable::Read(path);
  const int in_graph = table.RequireColumn("in_graph");
  const int graph_swath = table.RequireColumn("graph_swath");
  const int graph_ping = table.RequireColumn("graph_ping");
  EXPECT_EQ(table.Int(table.rows()[0], in_graph), 1);
  EXPECT_EQ(table.Int(table.rows()[1], in_graph), 0);
  EXPECT_EQ(table.Int(table.rows()[1], graph_swath), -1);
  EXPECT_EQ(table.Int(table.rows()[1], graph_ping), -1);
  EXPECT_EQ(table.Int(table.rows()[2], graph_swath), 1);
  EXPECT_EQ(table.Int(table.rows()[2], graph_ping), 7);
  EXPECT_EQ(testing::ReadText(path).substr(0, 84),
            "swath,ping,time,x,y,z,roll,pitch,yaw,altitude,speed,in_graph,graph_swath,graph_ping\n");
  EXPECT_THROW(WriteEveryPingTrajectoryCsv(path, every, {}), std::invalid_argument);
}

TEST(TrajectoryCsvTest, ColumnsByNameInAnyOrderExtraIgnoredOptionalAbsentIsZero) {
  const auto read = Parse(
      "yaw,extra,pitch,roll,z,y,x,time,ping,swath\n"
      "0.3,junk,0.2,0.1,3,2,1,10,0,1\n"
      "0.3,junk,0.2,0.1,3,2,1,11,0,0\n"
      "0.3,junk,0.2,0.1,3,2,1,12,1,1\n");
  ASSERT_EQ(read.size(), 2u);
  ASSERT_EQ(read[0].size(), 1u);
  ASSERT_EQ(read[1].size(), 2u);
  EXPECT_EQ(read[1][1].time_s, 12.0);
  EXPECT_EQ(read[1][0].position_m, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(read[1][0].rpy_rad, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(read[1][0].altitude_m, 0.0);
  EXPECT_EQ(read[1][0].speed_mps, 0.0);
}

constexpr const char* kHeader = "swath,ping,time,x,y,z,roll,pitch,yaw\n";

TEST(TrajectoryCsvTest, RequiredAltitudeAndSpeed) {
  const std::string message = InputErrorMessage([] {
    Parse(std::string(kHeader) + "0,0,1,0,0,0,0,0,0\n",
          {.altitude_speed = AltitudeSpeedColumns::kRequired});
  });
  EXPECT_TRUE(Contains(message, "traj.csv: line 1: missing column 'altitude'"));
}

TEST(TrajectoryCsvTest, PingsMustRunInOrder) {
  const std::string message = InputErrorMessage(
      [] { Parse(std::string(kHeader) + "0,0,1,0,0,0,0,0,0\n0,2,2,0,0,0,0,0,0\n"); });
  EXPECT_TRUE(Contains(message, "traj.csv: line 3: swath 0: expected ping 1"));
  EXPECT_TRUE(Contains(message, "got 2"));
}

TEST(TrajectoryCsvTest, TimeMustIncreaseWithinASwath) {
  const std::string message = InputErrorMessage(
      [] { Parse(std::string(kHeader) + "0,0,12.5,0,0,0,0,0,0\n0,1,12.5,0,0,0,0,0,0\n"); });
  EXPECT_EQ(message, "traj.csv: line 3: time 12.5 s is not after the previous ping's 12.5 s");
}

TEST(TrajectoryCsvTest, NonFiniteValuesNameLineAndColumn) {
  const std::string message = InputErrorMessage(
      [] { Parse(std::string(kHeader) + "0,0,1,0,0,0,0,0,0\n0,1,2,0,inf,0,0,0,0\n"); });
  EXPECT_TRUE(
      Contains(message, "traj.csv: line 3: column 'y': expected a finite number, got 'inf'"));
}

TEST(TrajectoryCsvTest, UnknownSwath) {
  const std::string message = InputErrorMessage([] {
    Parse(std::string(kHeader) + "0,0,1,0,0,0,0,0,0\n2,0,2,0,0,0,0,0,0\n", {.expected_swaths = 2});
  });
  EXPECT_EQ(message, "traj.csv: line 3: unknown swath 2 (the survey has 2)");
  const auto read = Parse(std::string(kHeader) + "1,0,1,0,0,0,0,0,0\n", {.expected_swaths = 3});
  ASSERT_EQ(read.size(), 3u);
  EXPECT_TRUE(read[0].empty());
  EXPECT_EQ(read[1].size(), 1u);
}

TEST(TrajectoryCsvTest, ChronologicalSwaths) {
  const std::string text =
      std::string(kHeader) + "0,0,1,0,0,0,0,0,0\n0,1,5,0,0,0,0,0,0\n1,0,4,0,0,0,0,0,0\n";
  EXPECT_NO_THROW(Parse(text));
  const std::string message =
      InputErrorMessage([&] { Parse(text, {.swath_time_order = SwathTimeOrder::kChronological}); });
  EXPECT_TRUE(Contains(message,
                       "traj.csv: line 4: swath 1 starts at 4 s, not after swath 0 "
                       "ended at 5 s (line 3)"));
}

TEST(CorrespondencesCsvTest, RoundTripAndErrors) {
  const testing::ScratchDir scratch;
  const Survey survey = testing::MakeSyntheticSurvey();
  const auto& written = survey.truth->correspondences;
  WriteCorrespondencesCsv(scratch.path() / "c.csv", written);
  const auto read = ReadCorrespondencesCsv(scratch.path() / "c.csv", {.expected_swaths = 2});
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].swath_a, written[i].swath_a);
    EXPECT_EQ(read[i].ping_a, written[i].ping_a);
    EXPECT_EQ(read[i].bin_a, written[i].bin_a);
    EXPECT_EQ(read[i].swath_b, written[i].swath_b);
    EXPECT_EQ(read[i].ping_b, written[i].ping_b);
    EXPECT_EQ(read[i].bin_b, written[i].bin_b);
    EXPECT_EQ(read[i].point_world_m, written[i].point_world_m);
  }
  const auto parse = [](const std::string& text) {
    ParseCorrespondencesCsv(CsvTable::Parse(text, "c.csv"), {.expected_swaths = 2});
  };
  const std::string header = "swath_a,ping_a,bin_a,swath_b,ping_b,bin_b,x,y,z\n";
  EXPECT_TRUE(Contains(InputErrorMessage([&] { parse(header + "0,1,2,3,4,5,6,7,8\n"); }),
                       "c.csv: line 2: column 'swath_b': unknown swath 3 (the survey has 2)"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { parse(header + "0,1,2,1,4,5,6,nan,8\n"); }),
                       "c.csv: line 2: column 'y': expected a finite number"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { parse("swath_a,ping_a\n0,1\n"); }),
                       "c.csv: line 1: missing column 'bin_a'"));
}

}  // namespace
}  // namespace sss::io
