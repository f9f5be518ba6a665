// Simulated position fixes: GNSS at the surface, USBL with outliers, their errors, their random
// streams, and the INS initialised from the first GNSS fix.
#include "sss/sim/fixes.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sss/sim/simulator.h"

namespace sss::sim {
namespace {

// A survey of `pings` pings at 1 Hz from `start_s`, split into `swaths` equal swaths; the
// vehicle zigzags north (ping k at north k m, east 0 or 3 m alternately), so that linear
// interpolation between two pings differs from either ping.
std::vector<Trajectory> Zigzag(int pings, int swaths = 2, double start_s = 100.0) {
  std::vector<Trajectory> truth(swaths);
  for (int k = 0; k < pings; ++k) {
    PingNav ping;
    ping.time_s = start_s + k;
    ping.position_m = Eigen::Vector3d(k, (k % 2) * 3.0, 20.0);
    truth[static_cast<size_t>(k) * swaths / pings].push_back(ping);
  }
  return truth;
}

FixOptions UsblOnly(double interval_s, double outlier_fraction) {
  FixOptions o;
  o.usbl_interval_s = interval_s;
  o.usbl_outlier_fraction = outlier_fraction;
  return o;
}

struct AxisStatistics {
  double mean_north = 0.0, mean_east = 0.0, std_north = 0.0, std_east = 0.0;
};

AxisStatistics Statistics(const std::vector<Eigen::Vector2d>& errors) {
  AxisStatistics s;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero(), sum_sq = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& e : errors) {
    sum += e;
    sum_sq += e.cwiseProduct(e);
  }
  const double n = static_cast<double>(errors.size());
  const Eigen::Vector2d mean = sum / n;
  s.mean_north = mean.x();
  s.mean_east = mean.y();
  s.std_north = std::sqrt(sum_sq.x() / n - mean.x() * mean.x());
  s.std_east = std::sqrt(sum_sq.y() / n - mean.y() * mean.y());
  return s;
}

TEST(FixesTest, NoFixesByDefault) {
  const FixOptions o;
  EXPECT_FALSE(o.Enabled());
  EXPECT_EQ(o.Check(), "");
  const SimulatedFixes fixes = SimulateFixes(Zigzag(100), o, 1);
  EXPECT_TRUE(fixes.fixes.empty());
  EXPECT_TRUE(fixes.truth.empty());
  EXPECT_TRUE(SimulateFixes({}, UsblOnly(1.0, 0.0), 1).fixes.empty());
}

TEST(FixesTest, SurfaceGnssAtTheFirstAndLastPing) {
  FixOptions o;
  o.surface_gnss = true;
  const std::vector<Trajectory> truth = Zigzag(101);
  const SimulatedFixes fixes = SimulateFixes(truth, o, 1);
  ASSERT_EQ(fixes.fixes.size(), 2u);
  ASSERT_EQ(fixes.truth.size(), 2u);
  const PingNav& first = truth.front().front();
  const PingNav& last = truth.back().back();
  EXPECT_EQ(fixes.fixes[0].time_s, first.time_s);
  EXPECT_EQ(fixes.fixes[1].time_s, last.time_s);
  EXPECT_EQ(fixes.fixes[1].time_s, 200.0);
  for (int i = 0; i < 2; ++i) {
    const PingNav& ping = i == 0 ? first : last;
    EXPECT_EQ(fixes.fixes[i].source, "gnss");
    EXPECT_EQ(fixes.fixes[i].sigma_m, 1.5);
    EXPECT_FALSE(fixes.truth[i].outlier);
    EXPECT_GT(fixes.truth[i].error_m.norm(), 0.0);
    EXPECT_LT(
        (fixes.fixes[i].position_m - ping.position_m.head<2>() - fixes.truth[i].error_m).norm(),
        1e-12);
  }
}

TEST(FixesTest, GnssErrorIsGaussianWithItsSigma) {
  FixOptions o;
  o.surface_gnss = true;
  o.gnss_sigma_m = 1.5;
  const std::vector<Trajectory> truth = Zigzag(10);
  std::vector<Eigen::Vector2d> errors;
  for (uint64_t seed = 0; seed < 1000; ++seed)
    for (const FixTruth& t : SimulateFixes(truth, o, seed).truth) errors.push_back(t.error_m);
  ASSERT_EQ(errors.size(), 2000u);
  const AxisStatistics s = Statistics(errors);
  EXPECT_NEAR(s.std_north, 1.5, 0.15);
  EXPECT_NEAR(s.std_east, 1.5, 0.15);
  EXPECT_NEAR(s.mean_north, 0.0, 0.11);  // 3 x 1.5 / sqrt(2000)
  EXPECT_NEAR(s.mean_east, 0.0, 0.11);
}

TEST(FixesTest, UsblTimesAreSpacedByTheIntervalUpToTheLastPing) {
  // Pings at 100 .. 160 s: fixes at 107, 114, ..., 156 (163 is after the last ping).
  const SimulatedFixes seven = SimulateFixes(Zigzag(61), UsblOnly(7.0, 0.0), 1);
  ASSERT_EQ(seven.fixes.size(), 8u);
  for (size_t i = 0; i < seven.fixes.size(); ++i) {
    EXPECT_EQ(seven.fixes[i].time_s, 100.0 + 7.0 * (i + 1));
    EXPECT_EQ(seven.fixes[i].source, "usbl");
    EXPECT_EQ(seven.fixes[i].sigma_m, 2.0);
  }
  // An interval that divides the survey: the last fix is at the last ping, none at the first.
  const SimulatedFixes six = SimulateFixes(Zigzag(61), UsblOnly(6.0, 0.0), 1);
  ASSERT_EQ(six.fixes.size(), 10u);
  EXPECT_EQ(six.fixes.front().time_s, 106.0);
  EXPECT_EQ(six.fixes.back().time_s, 160.0);
  // A fractional interval over 20 s: 0.25 s x 80; times as start + k x interval exactly.
  const SimulatedFixes quarter = SimulateFixes(Zigzag(21), UsblOnly(0.25, 0.0), 1);
  ASSERT_EQ(quarter.fixes.size(), 80u);
  EXPECT_EQ(quarter.fixes.back().time_s, 120.0);
}

TEST(FixesTest, GnssAndUsblTogetherInTimeOrder) {
  FixOptions o = UsblOnly(10.0, 0.0);
  o.surface_gnss = true;
  const SimulatedFixes fixes = SimulateFixes(Zigzag(61), o, 3);
  ASSERT_EQ(fixes.fixes.size(), 2u + 6u);
  EXPECT_EQ(fixes.fixes.front().source, "gnss");
  EXPECT_EQ(fixes.fixes.front().time_s, 100.0);
  // The last USBL fix and the last GNSS fix are both at 160 s: GNSS first at equal times.
  EXPECT_EQ(fixes.fixes[5].source, "usbl");
  EXPECT_EQ(fixes.fixes[6].source, "gnss");
  EXPECT_EQ(fixes.fixes[6].time_s, 160.0);
  EXPECT_EQ(fixes.fixes[7].source, "usbl");
  EXPECT_EQ(fixes.fixes[7].time_s, 160.0);
  for (size_t i = 1; i < fixes.fixes.size(); ++i)
    EXPECT_LE(fixes.fixes[i - 1].time_s, fixes.fixes[i].time_s);
  int gnss = 0;
  for (const PositionFix& f : fixes.fixes) gnss += f.source == "gnss" ? 1 : 0;
  EXPECT_EQ(gnss, 2);
}

TEST(FixesTest, UsblErrorIsGaussianWithItsSigma) {
  FixOptions o = UsblOnly(1.0, 0.0);
  o.usbl_sigma_m = 2.0;
  const std::vector<Trajectory> truth = Zigzag(2001, 5);
  const SimulatedFixes fixes = SimulateFixes(truth, o, 11);
  ASSERT_EQ(fixes.fixes.size(), 2000u);
  std::vector<Eigen::Vector2d> errors;
  for (size_t i = 0; i < fixes.fixes.size(); ++i) {
    EXPECT_FALSE(fixes.truth[i].outlier);
    // The recorded error is the fix minus the true position (here exactly a ping).
    const Eigen::Vector2d true_position = TruePositionAt(truth, fixes.fixes[i].time_s);
    EXPECT_LT((fixes.fixes[i].position_m - true_position - fixes.truth[i].error_m).norm(), 1e-9);
    errors.push_back(fixes.truth[i].error_m);
  }
  const AxisStatistics s = Statistics(errors);
  EXPECT_NEAR(s.std_north, 2.0, 0.2);
  EXPECT_NEAR(s.std_east, 2.0, 0.2);
  EXPECT_NEAR(s.mean_north, 0.0, 0.14);  // 3 x 2 / sqrt(2000)
  EXPECT_NEAR(s.mean_east, 0.0, 0.14);
}

TEST(FixesTest, OutliersHaveTheFractionAndMagnitudesConfigured) {
  FixOptions o = UsblOnly(1.0, 0.2);
  o.usbl_outlier_min_m = 10.0;
  o.usbl_outlier_max_m = 40.0;
  const SimulatedFixes fixes = SimulateFixes(Zigzag(2001), o, 5);
  ASSERT_EQ(fixes.fixes.size(), 2000u);
  int outliers = 0;
  double magnitude_sum = 0.0;
  Eigen::Vector2d direction_sum = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < fixes.fixes.size(); ++i) {
    const double magnitude = fixes.truth[i].error_m.norm();
    EXPECT_EQ(fixes.fixes[i].sigma_m, o.usbl_sigma_m);  // the user cannot tell an outlier
    if (!fixes.truth[i].outlier) {
      EXPECT_LT(magnitude, 6.0 * o.usbl_sigma_m);
      continue;
    }
    ++outliers;
    EXPECT_GE(magnitude, 10.0);
    EXPECT_LE(magnitude, 40.0);
    magnitude_sum += magnitude;
    direction_sum += fixes.truth[i].error_m / magnitude;
  }
  // 400 expected, binomial std 17.9.
  EXPECT_GT(outliers, 330);
  EXPECT_LT(outliers, 470);
  EXPECT_NEAR(magnitude_sum / outliers, 25.0, 1.5);  // uniform on [10, 40]: std 8.7 / sqrt(400)
  EXPECT_LT(direction_sum.norm() / outliers, 0.15);  // random directions: ~0.035

  EXPECT_EQ(SimulateFixes(Zigzag(200), UsblOnly(1.0, 1.0), 5).fixes.size(), 199u);
  for (const FixTruth& t : SimulateFixes(Zigzag(200), UsblOnly(1.0, 1.0), 5).truth)
    EXPECT_TRUE(t.outlier);
  // A fixed magnitude when min = max.
  o = UsblOnly(1.0, 1.0);
  o.usbl_outlier_min_m = o.usbl_outlier_max_m = 17.0;
  for (const FixTruth& t : SimulateFixes(Zigzag(50), o, 5).truth)
    EXPECT_NEAR(t.error_m.norm(), 17.0, 1e-9);
}

// Changing the outlier fraction changes which fixes are outliers, not the others' errors.
TEST(FixesTest, OutlierFractionLeavesTheOtherFixesAlone) {
  const SimulatedFixes clean = SimulateFixes(Zigzag(300), UsblOnly(1.0, 0.0), 9);
  const SimulatedFixes noisy = SimulateFixes(Zigzag(300), UsblOnly(1.0, 0.3), 9);
  ASSERT_EQ(clean.fixes.size(), noisy.fixes.size());
  int outliers = 0;
  for (size_t i = 0; i < clean.fixes.size(); ++i) {
    if (noisy.truth[i].outlier) {
      ++outliers;
      continue;
    }
    EXPECT_EQ(noisy.fixes[i].position_m, clean.fixes[i].position_m);
  }
  EXPECT_GT(outliers, 50);
}

TEST(FixesTest, TinySigmaGivesTheInterpolatedTruePosition) {
  FixOptions o = UsblOnly(0.5, 0.0);
  o.usbl_sigma_m = 1e-9;
  o.surface_gnss = true;
  o.gnss_sigma_m = 1e-9;
  const std::vector<Trajectory> truth = Zigzag(41, 3);
  const SimulatedFixes fixes = SimulateFixes(truth, o, 2);
  ASSERT_EQ(fixes.fixes.size(), 2u + 80u);
  for (const PositionFix& f : fixes.fixes) {
    // Ping k at time 100 + k is at (k, 0 or 3): halfway between two pings, east is 1.5 m.
    const double k = f.time_s - 100.0;
    const bool on_ping = k == std::floor(k);
    const Eigen::Vector2d expected(k, on_ping ? (static_cast<int>(k) % 2) * 3.0 : 1.5);
    EXPECT_LT((f.position_m - expected).norm(), 1e-6) << f.source << " at " << f.time_s;
  }
}

TEST(FixesTest, TruePositionInterpolatesAcrossSwathsAndClamps) {
  const std::vector<Trajectory> truth = Zigzag(10, 2);  // swath 0: pings 0-4, swath 1: 5-9
  ASSERT_EQ(truth[0].size(), 5u);
  EXPECT_TRUE(TruePositionAt(truth, 104.25).isApprox(Eigen::Vector2d(4.25, 0.75)));
  EXPECT_TRUE(TruePositionAt(truth, 105.0).isApprox(Eigen::Vector2d(5.0, 3.0)));
  EXPECT_TRUE(TruePositionAt(truth, 90.0).isApprox(Eigen::Vector2d(0.0, 0.0)));
  EXPECT_TRUE(TruePositionAt(truth, 200.0).isApprox(Eigen::Vector2d(9.0, 3.0)));
  // An empty swath between two is skipped.
  std::vector<Trajectory> gap = truth;
  gap.insert(gap.begin() + 1, Trajectory{});
  EXPECT_TRUE(TruePositionAt(gap, 104.5).isApprox(Eigen::Vector2d(4.5, 1.5)));
}

TEST(FixesTest, DeterministicForASeed) {
  FixOptions o = UsblOnly(2.0, 0.1);
  o.surface_gnss = true;
  const std::vector<Trajectory> truth = Zigzag(200);
  const SimulatedFixes a = SimulateFixes(truth, o, 21);
  const SimulatedFixes b = SimulateFixes(truth, o, 21);
  const SimulatedFixes other = SimulateFixes(truth, o, 22);
  ASSERT_EQ(a.fixes.size(), b.fixes.size());
  ASSERT_EQ(a.fixes.size(), other.fixes.size());
  int differ = 0;
  for (size_t i = 0; i < a.fixes.size(); ++i) {
    EXPECT_EQ(a.fixes[i].time_s, b.fixes[i].time_s);
    EXPECT_EQ(a.fixes[i].position_m, b.fixes[i].position_m);
    EXPECT_EQ(a.truth[i].outlier, b.truth[i].outlier);
    differ += a.fixes[i].position_m != other.fixes[i].position_m ? 1 : 0;
  }
  EXPECT_EQ(differ, static_cast<int>(a.fixes.size()));
}

TEST(FixesTest, CheckRejectsBadValues) {
  auto error = [](auto change) {
    FixOptions o;
    change(o);
    return o.Check();
  };
  EXPECT_EQ(error([](FixOptions&) {}), "");
  EXPECT_EQ(error([](FixOptions& o) { o.gnss_sigma_m = -1.0; }),
            "gnss_sigma_m: expected a number > 0");
  EXPECT_EQ(error([](FixOptions& o) { o.gnss_sigma_m = 0.0; }),
            "gnss_sigma_m: expected a number > 0");
  EXPECT_EQ(error([](FixOptions& o) { o.usbl_sigma_m = -0.5; }),
            "usbl_sigma_m: expected a number > 0");
  EXPECT_EQ(error([](FixOptions& o) { o.usbl_interval_s = -10.0; }),
            "usbl_interval_s: expected a number >= 0");
  EXPECT_EQ(error([](FixOptions& o) { o.usbl_interval_s = NAN; }),
            "usbl_interval_s: expected a number >= 0");
  EXPECT_EQ(error([](FixOptions& o) { o.usbl_outlier_fraction = 1.1; }),
            "usbl_outlier_fraction: expected a number in [0, 1]");
  EXPECT_EQ(error([](FixOptions& o) { o.usbl_outlier_fraction = -0.01; }),
            "usbl_outlier_fraction: expected a number in [0, 1]");
  EXPECT_EQ(error([](FixOptions& o) { o.usbl_outlier_min_m = -1.0; }),
            "usbl_outlier_min_m: expected a number >= 0");
  EXPECT_EQ(error([](FixOptions& o) { o.usbl_outlier_min_m = 50.0; }),
            "usbl_outlier_max_m: expected a number >= usbl_outlier_min_m");
  // The survey's Check names the section.
  SimulatorOptions survey = PresetOptions("small");
  survey.fixes.usbl_sigma_m = -2.0;
  EXPECT_EQ(survey.Check(), "fixes.usbl_sigma_m: expected a number > 0");
}

// The `small` survey with a cheap image (the fixes and the DR do not depend on it).
SimulatorOptions CheapSmall() {
  SimulatorOptions o = PresetOptions("small");
  o.sonar.bins_per_side = 16;
  o.seabed.cell_size_m = 1.0;
  o.oracle.points_per_hectare = 0.0;
  o.imaging.along_track_rays = 1;
  return o;
}

TEST(FixesSimulationTest, FixesOffGiveNoFixesAndLeaveTheDeadReckoningAlone) {
  SimulatorOptions o = CheapSmall();
  const SimulationResult off = Simulate(o);
  EXPECT_TRUE(off.fixes.empty());
  EXPECT_TRUE(off.fix_truth.empty());

  // Fixes on, INS not initialised from them: the same survey, plus fixes.
  o.fixes.surface_gnss = true;
  o.fixes.usbl_interval_s = 5.0;
  o.fixes.ins_initialised_from_gnss = false;
  const SimulationResult on = Simulate(o);
  ASSERT_EQ(on.survey.swaths.size(), off.survey.swaths.size());
  for (size_t w = 0; w < on.survey.swaths.size(); ++w) {
    ASSERT_EQ(on.survey.swaths[w].nav.size(), off.survey.swaths[w].nav.size());
    for (size_t p = 0; p < on.survey.swaths[w].nav.size(); ++p) {
      EXPECT_EQ(on.survey.swaths[w].nav[p].position_m, off.survey.swaths[w].nav[p].position_m);
      EXPECT_EQ(on.survey.truth->trajectory[w][p].position_m,
                off.survey.truth->trajectory[w][p].position_m);
    }
  }
  EXPECT_EQ(on.report.drift.final_error_m, off.report.drift.final_error_m);
  // 229.8 s of survey: 2 GNSS + 45 USBL fixes.
  const double duration_s = on.survey.swaths.back().nav.back().time_s;
  ASSERT_EQ(on.fixes.size(), 2u + static_cast<size_t>(std::floor(duration_s / 5.0)));
  ASSERT_EQ(on.fix_truth.size(), on.fixes.size());
  EXPECT_GT(on.fixes.size(), 40u);
}

TEST(FixesSimulationTest, InsInitialisedFromGnssShiftsTheDeadReckoningByTheFirstFixError) {
  SimulatorOptions o = CheapSmall();
  o.fixes.surface_gnss = true;
  o.fixes.gnss_sigma_m = 3.0;
  o.fixes.ins_initialised_from_gnss = false;
  const SimulationResult plain = Simulate(o);
  o.fixes.ins_initialised_from_gnss = true;
  const SimulationResult shifted = Simulate(o);

  ASSERT_EQ(shifted.fixes.size(), 2u);
  EXPECT_EQ(shifted.fixes[0].position_m, plain.fixes[0].position_m);  // same fixes either way
  const Eigen::Vector2d error = shifted.fix_truth[0].error_m;
  EXPECT_GT(error.norm(), 0.1);
  // The first GNSS fix is where the DR now starts.
  const PingNav& start = shifted.survey.swaths.front().nav.front();
  EXPECT_LT((start.position_m.head<2>() - shifted.fixes[0].position_m).norm(), 1e-9);
  for (size_t w = 0; w < shifted.survey.swaths.size(); ++w)
    for (size_t p = 0; p < shifted.survey.swaths[w].nav.size(); ++p) {
      const PingNav& a = shifted.survey.swaths[w].nav[p];
      const PingNav& b = plain.survey.swaths[w].nav[p];
      EXPECT_LT((a.position_m.head<2>() - b.position_m.head<2>() - error).norm(), 1e-9);
      EXPECT_EQ(a.position_m.z(), b.position_m.z());
      EXPECT_EQ(a.rpy_rad, b.rpy_rad);
    }
  // The reported drift is that of the shifted DR.
  const PingNav& end = shifted.survey.swaths.back().nav.back();
  const PingNav& true_end = shifted.survey.truth->trajectory.back().back();
  EXPECT_NEAR(shifted.report.drift.final_error_m,
              (end.position_m - true_end.position_m).head<2>().norm(), 1e-9);
  EXPECT_NE(shifted.report.drift.final_error_m, plain.report.drift.final_error_m);

  // Without surface GNSS the option does nothing: the DR starts at the true first pose.
  o.fixes.surface_gnss = false;
  o.fixes.usbl_interval_s = 5.0;
  const SimulationResult usbl = Simulate(o);
  EXPECT_EQ(usbl.survey.swaths.front().nav.front().position_m.head<2>(),
            usbl.survey.truth->trajectory.front().front().position_m.head<2>());
}

}  // namespace
}  // namespace sss::sim
