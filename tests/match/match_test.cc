// Matching on the `small` preset against the simulator's truth: precision and counts, the sliding
// check against injected outliers, lines flown in opposite directions, and pairs without overlap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>

#include <opencv2/features2d.hpp>

#include "sss/core/pose.h"
#include "sss/match/evaluate.h"
#include "sss/match/survey_matcher.h"
#include "sss/sim/random.h"
#include "sss/sim/simulator.h"

namespace sss::match {
namespace {

struct SmallRun {
  Survey survey;
  SurveyMatches matches;
  std::vector<MatchQuality> quality;
};

SmallRun MatchSmall(uint64_t seed, const SurveyMatchOptions& options = {}) {
  sim::SimulatorOptions o = sim::PresetOptions("small");
  o.seed = seed;
  SmallRun run;
  run.survey = sim::Simulate(o).survey;
  run.matches = MatchSurvey(run.survey, LoggedNavigation(run.survey), options);
  std::vector<std::pair<int, int>> pairs;
  for (const image::SwathOverlap& p : run.matches.overlapping_pairs) pairs.emplace_back(p.swath_a, p.swath_b);
  run.quality = EvaluateMatches(run.matches.pixel_matches, run.survey, pairs);
  return run;
}

const MatchQuality* Find(const std::vector<MatchQuality>& quality, int a, int b) {
  for (const MatchQuality& q : quality)
    if (q.swath_a == a && q.swath_b == b) return &q;
  return nullptr;
}

// Floors measured on seeds 1 and 2 (79-84 and 53-64 correct matches, 98.8-100 % precision on the
// adjacent pairs), with margin. EPE: the median end-point error is well below a ping and a few bins.
TEST(MatchTest, SmallSurveyMatchesAgainstTruth) {
  for (uint64_t seed : {1, 2}) {
    const SmallRun run = MatchSmall(seed);
    int total = 0, correct = 0;
    for (auto [a, b] : {std::pair{0, 1}, std::pair{1, 2}}) {
      const MatchQuality* q = Find(run.quality, a, b);
      ASSERT_NE(q, nullptr) << "seed " << seed << ": pair " << a << "-" << b << " not overlapping";
      EXPECT_GE(q->correct, 40) << "seed " << seed << " pair " << a << "-" << b;
      EXPECT_GE(q->precision, 0.95) << "seed " << seed << " pair " << a << "-" << b;
      EXPECT_LT(q->epe_u_median, 1.5);
      EXPECT_LT(q->epe_v_median, 4.0);
      total += q->matches;
      correct += q->correct;
    }
    EXPECT_GE(static_cast<double>(correct) / total, 0.97) << "seed " << seed;
  }
}

// Lines 0 and 1 of `small` are flown in opposite directions (canonical images rotated 180
// degrees). Orienting keypoints by heading is what makes them match: without it, most of the
// correct matches are lost.
TEST(MatchTest, OppositeDirectionLinesAreMatched) {
  const SmallRun oriented = MatchSmall(1);
  const Trajectory& l0 = oriented.survey.swaths[0].nav;
  const Trajectory& l1 = oriented.survey.swaths[1].nav;
  ASSERT_GT(std::abs(WrapAngle(l0[l0.size() / 2].rpy_rad.z() - l1[l1.size() / 2].rpy_rad.z())), 0.9 * std::numbers::pi);
  const MatchQuality* q = Find(oriented.quality, 0, 1);
  ASSERT_NE(q, nullptr);
  EXPECT_GE(q->correct, 40);
  EXPECT_GE(q->precision, 0.95);

  SurveyMatchOptions unoriented;
  unoriented.features.orient_by_heading = false;
  const SmallRun plain = MatchSmall(1, unoriented);
  const MatchQuality* p = Find(plain.quality, 0, 1);
  ASSERT_NE(p, nullptr);
  EXPECT_LT(p->correct * 3, q->correct) << "orientation by heading should matter for opposite lines";
}

// The capped first search (first_radius_max_m): where the DR is close, the capped radius finds
// the pair; where the DR error exceeds the cap, the full DR-bound search takes over and finds
// exactly what an uncapped search finds.
TEST(MatchTest, CappedFirstRadiusFallsBackToTheFullBound) {
  sim::SimulatorOptions o = sim::PresetOptions("small");
  o.seed = 1;
  Survey survey = sim::Simulate(o).survey;
  const std::vector<std::pair<int, int>> pairs = {{0, 1}, {1, 2}};
  SurveyMatchOptions wide;
  wide.matching.drift_fraction = 0.2;  // a bound of 8 m + 0.2 x distance: ~40-60 m here
  auto match = [&](double cap) {
    SurveyMatchOptions options = wide;
    options.matching.first_radius_max_m = cap;
    SurveyMatches m = MatchSurvey(survey, LoggedNavigation(survey), options);
    return std::make_pair(m, EvaluateMatches(m.pixel_matches, survey, pairs));
  };
  // The logged DR is within ~1 m of the truth: a 5 m cap binds and finds the pairs.
  {
    const auto [m, quality] = match(5.0);
    const MatchQuality* q = Find(quality, 0, 1);
    ASSERT_NE(q, nullptr);
    EXPECT_GE(q->correct, 40);
    EXPECT_GE(q->precision, 0.95);
  }
  // Line 1's DR 15 m off (north): nothing agrees within 5 m, so the full bound is searched, with
  // the uncapped search's result.
  for (PingNav& p : survey.swaths[1].nav) p.position_m.x() += 15.0;
  const auto [capped, capped_quality] = match(5.0);
  const auto [uncapped, uncapped_quality] = match(0.0);
  ASSERT_EQ(capped.pixel_matches.size(), uncapped.pixel_matches.size());
  for (size_t k = 0; k < capped.pixel_matches.size(); ++k) {
    EXPECT_EQ(capped.pixel_matches[k].ping_a, uncapped.pixel_matches[k].ping_a);
    EXPECT_EQ(capped.pixel_matches[k].bin_b, uncapped.pixel_matches[k].bin_b);
  }
  const MatchQuality* q = Find(capped_quality, 0, 1);
  ASSERT_NE(q, nullptr);
  EXPECT_GE(q->correct, 40);
  EXPECT_GE(q->precision, 0.95);
}

// Wrong matches added to the correct ones are all rejected by the sliding check, and the correct
// ones are kept.
TEST(MatchTest, SlidingCheckRejectsInjectedOutliers) {
  const SmallRun run = MatchSmall(1);
  const std::vector<Trajectory> dr = LoggedNavigation(run.survey);
  const std::vector<std::vector<double>> along = DistanceAlongSurvey(dr);
  ASSERT_FALSE(run.matches.pairs.empty());
  const PairMatches& pair = run.matches.pairs.front();
  ASSERT_GE(pair.matches.size(), 40u);
  const int a = pair.swath_a, b = pair.swath_b;
  const SwathForMatching src{a, &run.matches.features[a], &along[a], dr[a][dr[a].size() / 2].rpy_rad.z()};
  const SwathForMatching dst{b, &run.matches.features[b], &along[b], dr[b][dr[b].size() / 2].rpy_rad.z()};
  const bool mirrored = std::abs(WrapAngle(src.heading_rad - dst.heading_rad)) > std::numbers::pi / 2;

  std::vector<TentativeMatch> tentative;
  for (const KeypointMatch& m : pair.matches) tentative.push_back({m.keypoint_a, m.keypoint_b, 100.0});
  const size_t good = tentative.size();
  // As many outliers as good matches: each source keypoint of a good match paired with a random
  // target keypoint at least 3 m from its correct partner (so it really is wrong).
  sim::Rng rng(7);
  const SwathFeatures& fb = run.matches.features[b];
  for (size_t k = 0; k < good; ++k) {
    int j = 0;
    do {
      j = static_cast<int>(rng.Uniform() * static_cast<double>(fb.keypoints.size()));
    } while ((fb.position_m[j] - fb.position_m[tentative[k].to]).norm() < 3.0);
    tentative.push_back({tentative[k].from, j, 100.0});
  }
  for (SlidingModel model : {SlidingModel::kGeoOffset, SlidingModel::kRowOffset}) {
    MatchOptions o;
    o.sliding = model;
    const SlidingFit fit = SlidingCheck(tentative, src, dst, o, mirrored);
    int kept_good = 0, kept_bad = 0;
    for (int k : fit.inliers) (static_cast<size_t>(k) < good ? kept_good : kept_bad)++;
    const char* name = model == SlidingModel::kGeoOffset ? "geo" : "row";
    EXPECT_GE(kept_good, static_cast<int>(0.9 * good)) << name;
    // A random pairing can land within the threshold of the model by chance; at most 3 %.
    EXPECT_LE(kept_bad, static_cast<int>(0.03 * good) + 1) << name;
  }
}

// A pair whose swaths are 1 km apart yields no matches and no error, as does a swath without
// keypoints.
TEST(MatchTest, PairWithoutOverlapYieldsNothing) {
  const SmallRun run = MatchSmall(1);
  const std::vector<Trajectory> dr = LoggedNavigation(run.survey);
  const std::vector<std::vector<double>> along = DistanceAlongSurvey(dr);
  SwathFeatures far = run.matches.features[1];
  for (Eigen::Vector2d& p : far.position_m) p += Eigen::Vector2d(1000.0, 0.0);
  const SwathForMatching a{0, &run.matches.features[0], &along[0], 0.0};
  const SwathForMatching b{1, &far, &along[1], std::numbers::pi};
  const PairMatches result = MatchSwathPair(a, b, MatchOptions{});
  EXPECT_TRUE(result.matches.empty());
  EXPECT_EQ(result.tentative_ab, 0);

  const SwathFeatures none;
  const SwathForMatching empty{1, &none, &along[1], std::numbers::pi};
  EXPECT_TRUE(MatchSwathPair(a, empty, MatchOptions{}).matches.empty());
  EXPECT_TRUE(MatchSwathPair(empty, a, MatchOptions{}).matches.empty());
}

// The same input and options give the same matches, with one thread or all.
TEST(MatchTest, Deterministic) {
  SurveyMatchOptions one;
  one.threads = 1;
  const SmallRun x = MatchSmall(2), y = MatchSmall(2, one);
  ASSERT_EQ(x.matches.pixel_matches.size(), y.matches.pixel_matches.size());
  for (size_t k = 0; k < x.matches.pixel_matches.size(); ++k) {
    EXPECT_EQ(x.matches.pixel_matches[k].ping_a, y.matches.pixel_matches[k].ping_a);
    EXPECT_EQ(x.matches.pixel_matches[k].bin_b, y.matches.pixel_matches[k].bin_b);
  }
}

// The AVX2 SIFT distance and inlier count (MatchOptions::simd, where the CPU has AVX2) give the
// scalar loops' matches exactly: every pair's counts, keypoints and descriptor distances.
TEST(MatchTest, SimdGivesTheScalarMatches) {
  SurveyMatchOptions scalar_options;
  scalar_options.matching.simd = false;
  const SmallRun simd = MatchSmall(1), scalar = MatchSmall(1, scalar_options);
  ASSERT_EQ(simd.matches.pairs.size(), scalar.matches.pairs.size());
  size_t compared = 0;
  for (size_t k = 0; k < simd.matches.pairs.size(); ++k) {
    const PairMatches& x = simd.matches.pairs[k];
    const PairMatches& y = scalar.matches.pairs[k];
    EXPECT_EQ(x.tentative_ab, y.tentative_ab);
    EXPECT_EQ(x.tentative_ba, y.tentative_ba);
    EXPECT_EQ(x.inliers_ab, y.inliers_ab);
    EXPECT_EQ(x.inliers_ba, y.inliers_ba);
    EXPECT_EQ(x.guided_ab, y.guided_ab);
    EXPECT_EQ(x.guided_ba, y.guided_ba);
    ASSERT_EQ(x.matches.size(), y.matches.size()) << "pair " << k;
    for (size_t m = 0; m < x.matches.size(); ++m) {
      EXPECT_EQ(x.matches[m].keypoint_a, y.matches[m].keypoint_a);
      EXPECT_EQ(x.matches[m].keypoint_b, y.matches[m].keypoint_b);
      EXPECT_EQ(x.matches[m].descriptor_distance, y.matches[m].descriptor_distance);
    }
    compared += x.matches.size();
  }
  EXPECT_GE(compared, 100u);
}

// Swaths made a few at a time (the pipelined tasks of MatchSurveyInGroups) give the all-at-once
// matches and keypoints, call each callback once per swath, and never hold more than `group`
// swaths between their waterfall and their keypoints. Without keep_features the matches are the
// same, every swath's keypoints are let go, and the swath in most pairs is made first.
TEST(MatchTest, GroupsGiveTheAllAtOnceMatches) {
  sim::SimulatorOptions so = sim::PresetOptions("small");
  so.seed = 2;
  const Survey survey = sim::Simulate(so).survey;
  const std::vector<Trajectory> nav = LoggedNavigation(survey);
  const int n = static_cast<int>(survey.swaths.size());
  ASSERT_GE(n, 3);
  const SurveyMatches whole = MatchSurveyInGroups(survey, nav, {}, 0);
  ASSERT_GT(whole.pixel_matches.size(), 50u);
  std::vector<int> pairs_of(n, 0);
  for (const image::SwathOverlap& p : whole.overlapping_pairs) ++pairs_of[p.swath_a], ++pairs_of[p.swath_b];
  const int most_paired = static_cast<int>(std::max_element(pairs_of.begin(), pairs_of.end()) - pairs_of.begin());
  ASSERT_NE(most_paired, 0);  // (so that the order is seen to change)
  struct Case {
    int group, threads;
    bool keep_features;
  };
  for (const Case c : {Case{1, 2, true}, Case{2, 2, true}, Case{2, 3, true}, Case{1, 2, false}, Case{2, 3, false}}) {
    const int group = c.group;
    SCOPED_TRACE(testing::Message() << "group " << group << ", threads " << c.threads << ", keep " << c.keep_features);
    SurveyMatchOptions o;
    o.threads = c.threads;
    o.keep_features = c.keep_features;
    std::mutex mutex;
    int in_flight = 0, most_in_flight = 0;
    std::vector<int> needed(n, 0), done(n, 0), detected(n, 0), needed_order;
    auto group_needed = [&](int first, int last) {
      std::lock_guard<std::mutex> lock(mutex);
      for (int s = first; s < last; ++s) ++needed[s], ++in_flight, needed_order.push_back(s);
      most_in_flight = std::max(most_in_flight, in_flight);
    };
    auto swath_done = [&](int s) {
      std::lock_guard<std::mutex> lock(mutex);
      ++done[s];
    };
    auto on_detected = [&](int s, image::CanonicalSwath& c) {
      std::lock_guard<std::mutex> lock(mutex);
      ++detected[s], --in_flight;
      EXPECT_EQ(cv::norm(c.intensity, whole.canonical[s].intensity, cv::NORM_INF), 0.0) << "swath " << s;
    };
    const SurveyMatches m = MatchSurveyInGroups(survey, nav, o, group, group_needed, swath_done, on_detected);
    EXPECT_LE(most_in_flight, group);
    EXPECT_EQ(needed, std::vector<int>(n, 1));
    EXPECT_EQ(done, std::vector<int>(n, 1));
    EXPECT_EQ(detected, std::vector<int>(n, 1));
    ASSERT_EQ(m.overlapping_pairs.size(), whole.overlapping_pairs.size());
    EXPECT_EQ(needed_order.front(), c.keep_features ? 0 : most_paired);
    for (int s = 0; s < n; ++s) {
      if (!c.keep_features) {
        EXPECT_TRUE(m.features[s].keypoints.empty() && m.features[s].descriptors.empty()) << "swath " << s;
        continue;
      }
      ASSERT_EQ(m.features[s].keypoints.size(), whole.features[s].keypoints.size()) << "swath " << s;
      EXPECT_EQ(cv::norm(m.features[s].descriptors, whole.features[s].descriptors, cv::NORM_INF), 0.0);
    }
    ASSERT_EQ(m.pixel_matches.size(), whole.pixel_matches.size());
    for (size_t k = 0; k < m.pixel_matches.size(); ++k) {
      EXPECT_EQ(m.pixel_matches[k].swath_a, whole.pixel_matches[k].swath_a);
      EXPECT_EQ(m.pixel_matches[k].ping_a, whole.pixel_matches[k].ping_a);
      EXPECT_EQ(m.pixel_matches[k].bin_a, whole.pixel_matches[k].bin_a);
      EXPECT_EQ(m.pixel_matches[k].swath_b, whole.pixel_matches[k].swath_b);
      EXPECT_EQ(m.pixel_matches[k].ping_b, whole.pixel_matches[k].ping_b);
      EXPECT_EQ(m.pixel_matches[k].bin_b, whole.pixel_matches[k].bin_b);
    }
  }
}

// The matching image has about square pixels: for `small` (0.156 m bins, ~0.3 m between pings)
// two ground bins per column, and its columns map back to canonical columns.
TEST(MatchTest, MatchingImageHasSquarePixels) {
  const SmallRun run = MatchSmall(1);
  const MatchingImage m = MakeMatchingImage(run.matches.canonical[0], run.matches.georeferences[0], FeatureOptions{});
  EXPECT_EQ(m.across_factor, 2);
  EXPECT_EQ(m.image.cols, 2 * m.columns_per_side);
  EXPECT_EQ(m.image.rows, run.matches.canonical[0].intensity.rows);
  // The last port column averages canonical columns 254 and 255, the first starboard one 256 and
  // 257: their centres straddle nadir.
  EXPECT_DOUBLE_EQ(m.CanonicalColumn(m.columns_per_side - 1), m.bins_per_side - 1.5);
  EXPECT_DOUBLE_EQ(m.CanonicalColumn(m.columns_per_side), m.bins_per_side + 0.5);
}

// The structure tensor's eigenvalue ratio: 0 on a straight edge at any angle and on a flat patch,
// near 1 at a right-angled corner and on a checkerboard.
TEST(MatchTest, CornerRatioSeparatesCornersFromEdges) {
  const int n = 41, c = 20;
  cv::Mat_<uchar> vertical(n, n, uchar{40}), diagonal(n, n, uchar{40}), corner(n, n, uchar{40}),
      checker(n, n, uchar{40}), flat(n, n, uchar{90});
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      if (x >= c) vertical(y, x) = 200;
      if (x + y >= 2 * c) diagonal(y, x) = 200;
      if (x >= c && y >= c) corner(y, x) = 200;
      if (((x / 2) + (y / 2)) % 2 == 0) checker(y, x) = 200;
    }
  EXPECT_LT(CornerRatio(vertical, c, c, 7), 1e-9);
  EXPECT_LT(CornerRatio(diagonal, c, c, 7), 0.02);
  EXPECT_GT(CornerRatio(corner, c, c, 7), 0.5);
  EXPECT_GT(CornerRatio(checker, c, c, 7), 0.5);
  EXPECT_EQ(CornerRatio(flat, c, c, 7), 0.0);
  // A corner just outside the window is an edge inside it.
  EXPECT_LT(CornerRatio(corner, c - 6, c + 6, 7), 1e-9);
  FeatureOptions bad;
  bad.corner_block_px = 6;
  EXPECT_NE(bad.Check().find("corner_block_px"), std::string::npos);
  bad = {};
  bad.min_corner_ratio = 1.5;
  EXPECT_NE(bad.Check().find("min_corner_ratio"), std::string::npos);
}

// Median displacement along a's look direction of the correct matches seen from opposite sides
// (positive: each sonar places the point nearer itself), m.
double OppositeSideDisplacement(const SmallRun& run) {
  std::vector<std::pair<int, int>> pairs;
  std::vector<MatchError> errors;
  EvaluateMatches(run.matches.pixel_matches, run.survey, pairs, {}, &errors);
  std::vector<double> along_look;
  for (const MatchError& e : errors)
    if (e.correct && e.opposite_sides) along_look.push_back(e.along_look_a_m);
  std::sort(along_look.begin(), along_look.end());
  return along_look.empty() ? 0.0 : along_look[along_look.size() / 2];
}

// `small` seed 15 has trawl marks and ripples, whose lit and shaded walls swap between two sonars
// looking from opposite sides: keypoints on those edges are matched nearer each sonar. Dropping
// edge-like keypoints (the default corner test) removes most of that displacement. Measured:
// +0.26 m without the test, +0.06 m with it.
TEST(MatchTest, CornerTestRemovesTheDisplacementOfEdgeMatches) {
  SurveyMatchOptions without;
  without.features.min_corner_ratio = 0.0;
  const SmallRun edges = MatchSmall(15, without), corners = MatchSmall(15);
  EXPECT_GT(OppositeSideDisplacement(edges), 0.18);
  EXPECT_LT(OppositeSideDisplacement(corners), 0.11);
  EXPECT_GT(OppositeSideDisplacement(corners), -0.05);
  // Most matches stay.
  EXPECT_GT(corners.matches.pixel_matches.size(), 0.8 * edges.matches.pixel_matches.size());
}

// GridFast's one FAST pass over the image finds, cell by cell, exactly what FAST run on each cell
// with a 4-px border finds (the paper's grid detector as first written), on a swath's matching
// image with its masked edges, and at another cell size and threshold.
TEST(MatchTest, GridFastEqualsFastCellByCell) {
  const SmallRun run = MatchSmall(1);
  for (const auto& [cell_px, threshold] : {std::pair{16, 6}, std::pair{23, 12}}) {
    FeatureOptions o;
    o.grid_cell_px = cell_px;
    o.fast_threshold = threshold;
    const MatchingImage m = MakeMatchingImage(run.matches.canonical[0], run.matches.georeferences[0], o);
    std::vector<cv::KeyPoint> expected;
    cv::Ptr<cv::FastFeatureDetector> fast = cv::FastFeatureDetector::create(o.fast_threshold, true);
    for (int y = 0; y < m.image.rows; y += cell_px)
      for (int x = 0; x < m.image.cols; x += cell_px) {
        const cv::Rect cell(x, y, std::min(cell_px, m.image.cols - x), std::min(cell_px, m.image.rows - y));
        const cv::Rect padded = (cell + cv::Size(8, 8) - cv::Point(4, 4)) & cv::Rect(0, 0, m.image.cols, m.image.rows);
        std::vector<cv::KeyPoint> found, inside;
        fast->detect(m.image(padded), found, m.mask(padded));
        for (cv::KeyPoint kp : found) {
          kp.pt += cv::Point2f(static_cast<float>(padded.x), static_cast<float>(padded.y));
          if (cell.contains(cv::Point(static_cast<int>(kp.pt.x), static_cast<int>(kp.pt.y)))) inside.push_back(kp);
        }
        std::sort(inside.begin(), inside.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
          if (a.response != b.response) return a.response > b.response;
          return a.pt.y != b.pt.y ? a.pt.y < b.pt.y : a.pt.x < b.pt.x;
        });
        for (int i = 0; i < std::min<int>(o.per_cell, static_cast<int>(inside.size())); ++i) {
          inside[i].class_id = i;
          expected.push_back(inside[i]);
        }
      }
    const std::vector<cv::KeyPoint> got = GridFast(m.image, m.mask, o);
    ASSERT_GT(expected.size(), 200u);
    ASSERT_EQ(got.size(), expected.size()) << "cell " << cell_px;
    for (size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].pt, expected[k].pt) << k;
      EXPECT_EQ(got[k].response, expected[k].response) << k;
      EXPECT_EQ(got[k].class_id, expected[k].class_id) << k;
      EXPECT_EQ(got[k].size, static_cast<float>(o.keypoint_size_px));
    }
  }
}

// The survey's SIFT descriptors (DescribeSift) are OpenCV's SIFT descriptors of the same
// keypoints up to float rounding: OpenCV's float descriptors hold integers (so the matcher's
// integer distances are exactly the float ones), and every byte but a few in 10,000 is the same
// integer, those few one off, for every keypoint of a swath.
TEST(MatchTest, SurveySiftDescriptorsAreOpenCvsUpToRounding) {
  const SmallRun run = MatchSmall(1);
  const FeatureOptions o;
  const SwathFeatures f = DetectFeatures(run.matches.canonical[0], run.matches.georeferences[0], o);
  ASSERT_EQ(f.descriptors.type(), CV_8U);
  ASSERT_EQ(f.descriptors.cols, 128);
  ASSERT_GT(f.descriptors.rows, 500);
  // The same keypoints, in matching-image columns again, described as floats.
  const MatchingImage m = MakeMatchingImage(run.matches.canonical[0], run.matches.georeferences[0], o);
  std::vector<cv::KeyPoint> keypoints = f.keypoints;
  for (cv::KeyPoint& kp : keypoints)
    kp.pt.x = static_cast<float>((kp.pt.x + 0.5 - m.bins_per_side) / m.across_factor + m.columns_per_side - 0.5);
  cv::Mat floats;
  cv::SIFT::create(0, 1)->compute(m.image, keypoints, floats);
  ASSERT_EQ(floats.type(), CV_32F);
  ASSERT_EQ(floats.rows, f.descriptors.rows);
  cv::Mat rounded;
  floats.convertTo(rounded, CV_8U);
  cv::Mat as_float;
  rounded.convertTo(as_float, CV_32F);
  EXPECT_EQ(cv::norm(floats, as_float, cv::NORM_INF), 0.0);  // OpenCV's floats are integers in 0-255
  cv::Mat difference;
  cv::absdiff(rounded, f.descriptors, difference);
  EXPECT_LE(cv::norm(difference, cv::NORM_INF), 1.0);
  EXPECT_LE(cv::countNonZero(difference), difference.total() / 10000);
  EXPECT_GT(cv::norm(floats, cv::NORM_INF), 100.0);  // not all zero
}

}  // namespace
}  // namespace sss::match
