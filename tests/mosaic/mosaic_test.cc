#include "sss/mosaic/mosaic.h"
#include "sss/mosaic/overview.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include <gtest/gtest.h>

#include "../image/test_surveys.h"
#include "sss/image/footprint.h"

namespace sss::mosaic {
namespace {

struct Front {
  std::vector<image::SwathGeoreference> geos;
  std::vector<image::CanonicalSwath> canonical;
};

Front MakeFront(const Survey& survey, const std::vector<Trajectory>& trajectories) {
  Front f;
  const image::CanonicalOptions o;
  for (size_t s = 0; s < survey.swaths.size(); ++s) {
    f.geos.push_back(image::MakeCanonicalGeoreference(trajectories[s], survey.sonar, o));
    f.canonical.push_back(image::MakeCanonical(survey.swaths[s], survey.sonar, f.geos.back(), o));
  }
  return f;
}

std::vector<Trajectory> Logged(const Survey& survey) {
  std::vector<Trajectory> out;
  for (const Swath& s : survey.swaths) out.push_back(s.nav);
  return out;
}

// A single bright canonical pixel lands in the mosaic cell under its geo-referenced position.
TEST(MosaicTest, PixelLandsWhereItIsGeoreferenced) {
  const sim::SimulationResult r = sim::Simulate(test::SmallOn(test::Relief::kFlat, test::Texture::kUniform));
  Front f = MakeFront(r.survey, r.survey.truth->trajectory);
  f.geos.erase(f.geos.begin() + 1, f.geos.end());
  f.canonical.erase(f.canonical.begin() + 1, f.canonical.end());
  image::CanonicalSwath& c = f.canonical[0];
  c.intensity.setTo(1.0f);
  const int ping = 180, column = 330;
  ASSERT_TRUE(c.mask(ping, column));
  c.intensity(ping, column) = 1000.0f;
  MosaicOptions o;
  o.resolution_m = 0.05;
  const Mosaic m = BuildMosaic(f.canonical, f.geos, o);
  cv::Point peak;
  cv::minMaxLoc(m.intensity, nullptr, nullptr, nullptr, &peak, m.intensity == m.intensity);
  const Eigen::Vector3d expected = f.geos[0].WorldOfGroundPixel(ping, column);
  const double north = m.grid.north_max_m - (peak.y + 0.5) * m.grid.resolution_m;
  const double east = m.grid.east_min_m + (peak.x + 0.5) * m.grid.resolution_m;
  EXPECT_LT(std::hypot(north - expected.x(), east - expected.y()), 0.1);
  EXPECT_EQ(m.coverage(peak.y, peak.x), 1);
}

TEST(MosaicTest, ConsistencyOfIdenticalAndIndependentLayers) {
  Mosaic m;
  m.grid = {100.0, 0.0, 0.25, 200, 200};
  m.layer_factor = 4;  // 1 m consistency cells: 50 x 50
  m.layer_rows = m.layer_cols = 50;
  cv::Mat_<float> texture(50, 50), noise(50, 50);
  cv::randu(texture, 0.5, 2.0);
  cv::randu(noise, 0.5, 2.0);
  auto layer = [](const cv::Mat_<float>& log_mean) {
    return SwathLayer{cv::Rect(0, 0, 50, 50), log_mean.clone(), cv::Mat_<uint16_t>(50, 50, uint16_t{16})};
  };
  m.layers = {layer(texture), layer(texture), layer(noise)};
  m.layers[1].log_mean.colRange(25, 50).setTo(std::nan(""));  // swath 1 sees half
  m.layers[1].seen.colRange(25, 50).setTo(0);
  m.layers[2].seen(0, 0) = 7;  // under half of the cell seen: not scored
  const ConsistencyReport report = MeasureConsistency(m, ConsistencyOptions{});
  ASSERT_EQ(report.pairs.size(), 3u);
  EXPECT_NEAR(report.pairs[0].ncc, 1.0, 1e-6);                     // 0-1: the same seabed
  EXPECT_NEAR(report.pairs[0].shared_area_m2, 50.0 * 25.0, 1e-6);  // half of 50 m x 50 m
  EXPECT_LT(std::abs(report.pairs[1].ncc), 0.15);                  // 0-2: independent
  EXPECT_EQ(report.pairs[1].shared_cells, 2500 - 1);
}

// A large mosaic's PNG is an overview: one pixel per f x f cells, the mean log intensity of the
// cells with data; a small one is drawn cell for cell.
TEST(MosaicTest, OverviewOfALargeMosaic) {
  Mosaic m;
  m.grid = {0.0, 0.0, 0.25, 1001, 300};
  m.intensity = cv::Mat_<float>(1001, 300, 1.0f);
  m.coverage = cv::Mat_<uchar>(1001, 300, uchar{1});
  m.intensity(cv::Rect(0, 0, 300, 500)).setTo(100.0f);  // the northern half is bright
  m.intensity.rowRange(999, 1001).setTo(std::nan(""));  // the last overview row has no data
  m.coverage.rowRange(999, 1001).setTo(0);
  EXPECT_EQ(OverviewFactor(m.grid, 500), 3);
  EXPECT_EQ(OverviewSize(m.grid, 500), cv::Size(100, 334));
  const cv::Mat picture = RenderMosaic(m, 500);
  ASSERT_EQ(picture.size(), cv::Size(100, 334));
  EXPECT_GT(picture.at<uchar>(10, 50), picture.at<uchar>(300, 50) + 30);  // bright north, dark south
  EXPECT_EQ(picture.at<uchar>(333, 50), 0);                                 // no data: black
  const cv::Mat coverage = RenderCoverage(m, 500);
  ASSERT_EQ(coverage.size(), cv::Size(100, 334));
  EXPECT_EQ(coverage.at<cv::Vec3b>(333, 0), cv::Vec3b(0, 0, 0));
  EXPECT_NE(coverage.at<cv::Vec3b>(332, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(RenderMosaic(m, 2000).size(), cv::Size(300, 1001));  // fits: every cell
}

TEST(MosaicTest, OnePassOverBothTrajectoriesEqualsTwoMosaics) {
  const sim::SimulationResult r = sim::Simulate(sim::PresetOptions("small"));
  const Front truth = MakeFront(r.survey, r.survey.truth->trajectory);
  const Front dr = MakeFront(r.survey, Logged(r.survey));
  for (const Blend blend : {Blend::kBestRange, Blend::kAverage}) {
    MosaicOptions o;
    o.blend = blend;
    o.resolution_m = 0.5;  // two sub-cells per cell side
    const std::vector<Mosaic> both = BuildMosaics(dr.canonical, {dr.geos, truth.geos}, o);
    ASSERT_EQ(both.size(), 2u);
    for (int k = 0; k < 2; ++k) {
      const Mosaic one = BuildMosaic(dr.canonical, k == 0 ? dr.geos : truth.geos, o);
      EXPECT_EQ(one.grid.rows, both[k].grid.rows);
      EXPECT_EQ(cv::norm(one.coverage, both[k].coverage, cv::NORM_INF), 0.0);
      cv::Mat_<float> a = one.intensity.clone(), b = both[k].intensity.clone();
      EXPECT_EQ(cv::countNonZero(a == a), cv::countNonZero(b == b));
      a.setTo(0, a != a);
      b.setTo(0, b != b);
      EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
      EXPECT_GT(cv::countNonZero(one.coverage >= 2), 1000);  // the swaths overlap
    }
  }
}

// The mosaics do not depend on how many threads draw and merge them: swaths drawn `threads` at a
// time, merged band by band of rows (3 threads over 2 mosaics: batches start on either mosaic),
// with and without sub-cells, for both blends; the consistency layers too.
TEST(MosaicTest, ThreadCountDoesNotChangeTheMosaics) {
  const sim::SimulationResult r = sim::Simulate(sim::PresetOptions("small"));
  const Front truth = MakeFront(r.survey, r.survey.truth->trajectory);
  const Front dr = MakeFront(r.survey, Logged(r.survey));
  for (const Blend blend : {Blend::kBestRange, Blend::kAverage})
    for (const double resolution_m : {0.25, 0.5}) {
      MosaicOptions o;
      o.blend = blend;
      o.resolution_m = resolution_m;
      o.threads = 1;
      const std::vector<Mosaic> one = BuildMosaics(dr.canonical, {dr.geos, truth.geos}, o);
      o.threads = 3;
      const std::vector<Mosaic> three = BuildMosaics(dr.canonical, {dr.geos, truth.geos}, o);
      for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(cv::norm(one[k].coverage, three[k].coverage, cv::NORM_INF), 0.0);
        EXPECT_EQ(cv::countNonZero(one[k].coverage >= 2), cv::countNonZero(three[k].coverage >= 2));
        EXPECT_GT(cv::countNonZero(one[k].coverage >= 2), 1000);
        cv::Mat_<float> a = one[k].intensity.clone(), b = three[k].intensity.clone();
        EXPECT_EQ(cv::countNonZero(a == a), cv::countNonZero(b == b));
        a.setTo(0, a != a);
        b.setTo(0, b != b);
        EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
        const ConsistencyReport ca = MeasureConsistency(one[k], {}), cb = MeasureConsistency(three[k], {});
        EXPECT_EQ(ca.mean_ncc, cb.mean_ncc);
        EXPECT_EQ(ca.scored_pairs, cb.scored_pairs);
      }
    }
}

// The four-cells-at-a-time loop (AVX2, where the CPU has it) draws the scalar loop's bits, on
// DR (turning pings: chord steps) and along the truth, and wide or narrow quads; and wide quads
// (flat seabed: positions linear in range) draw what 8-column quads draw, to the chord steps'
// 1e-4 of a quad.
TEST(MosaicTest, SimdAndWideQuadsDrawTheScalarMosaic) {
  const sim::SimulationResult r = sim::Simulate(sim::PresetOptions("small"));
  const Front truth = MakeFront(r.survey, r.survey.truth->trajectory);
  const Front dr = MakeFront(r.survey, Logged(r.survey));
  auto same_bits = [](const Mosaic& a, const Mosaic& b) {
    return a.intensity.size() == b.intensity.size() &&
           std::memcmp(a.intensity.data, b.intensity.data, a.intensity.total() * sizeof(float)) == 0 &&
           cv::norm(a.coverage, b.coverage, cv::NORM_INF) == 0.0;
  };
  for (const int columns : {8, 64}) {
    MosaicOptions o;
    o.columns_per_quad = columns;
    o.simd = false;
    const std::vector<Mosaic> scalar = BuildMosaics(dr.canonical, {dr.geos, truth.geos}, o);
    o.simd = true;
    const std::vector<Mosaic> simd = BuildMosaics(dr.canonical, {dr.geos, truth.geos}, o);
    for (int k = 0; k < 2; ++k) EXPECT_TRUE(same_bits(scalar[k], simd[k])) << columns << " columns, mosaic " << k;
  }
  MosaicOptions narrow, wide;
  narrow.columns_per_quad = 8;
  wide.columns_per_quad = 64;
  const Mosaic a = BuildMosaic(dr.canonical, dr.geos, narrow), b = BuildMosaic(dr.canonical, dr.geos, wide);
  ASSERT_EQ(a.intensity.size(), b.intensity.size());
  int both = 0, close = 0, only_one = 0;
  for (int row = 0; row < a.intensity.rows; ++row)
    for (int col = 0; col < a.intensity.cols; ++col) {
      const float x = a.intensity(row, col), y = b.intensity(row, col);
      if (std::isnan(x) != std::isnan(y)) ++only_one;
      if (std::isnan(x) || std::isnan(y)) continue;
      ++both;
      close += std::abs(x - y) <= 1e-3f * std::abs(x);
    }
  EXPECT_GT(both, 100000);
  EXPECT_GE(close, both - both / 10000);  // all but tie flips of the 4 mm score steps
  EXPECT_LE(only_one, both / 10000);      // cells on a quad edge
}

// From a SwathSource (swaths loaded one at a time, as from disk) the mosaics are the in-memory
// ones, each swath is loaded once, in order, and let go before the next but one is loaded.
TEST(MosaicTest, SwathSourceGivesTheSameMosaicsOneSwathAtATime) {
  const sim::SimulationResult r = sim::Simulate(sim::PresetOptions("small"));
  const Front truth = MakeFront(r.survey, r.survey.truth->trajectory);
  const Front dr = MakeFront(r.survey, Logged(r.survey));
  MosaicOptions o;
  o.threads = 2;
  const std::vector<Mosaic> memory = BuildMosaics(dr.canonical, {dr.geos, truth.geos}, o);
  std::vector<int> loads;
  std::vector<std::weak_ptr<const image::CanonicalSwath>> handed(dr.canonical.size());
  int most_alive = 0;
  SwathSource source;
  source.swaths = static_cast<int>(dr.canonical.size());
  source.usable = [&](int s) { return UsableBinsOf(dr.canonical[s], o.turns); };
  source.load = [&](int s) {
    loads.push_back(s);
    auto copy = std::make_shared<const image::CanonicalSwath>(dr.canonical[s]);
    handed[s] = copy;
    int alive = 0;
    for (const auto& w : handed) alive += !w.expired();
    most_alive = std::max(most_alive, alive);
    return copy;
  };
  const std::vector<Mosaic> streamed = BuildMosaics(source, {dr.geos, truth.geos}, o);
  EXPECT_EQ(loads, std::vector<int>({0, 1, 2}));
  EXPECT_EQ(most_alive, 1);  // two mosaics on two threads: one swath per batch
  for (const auto& w : handed) EXPECT_TRUE(w.expired());
  ASSERT_EQ(streamed.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(streamed[k].intensity.size(), memory[k].intensity.size());
    EXPECT_EQ(std::memcmp(streamed[k].intensity.data, memory[k].intensity.data,
                          memory[k].intensity.total() * sizeof(float)), 0);
    EXPECT_EQ(cv::norm(streamed[k].coverage, memory[k].coverage, cv::NORM_INF), 0.0);
    EXPECT_EQ(MeasureConsistency(streamed[k], {}).mean_ncc, MeasureConsistency(memory[k], {}).mean_ncc);
  }
  // The grid's extent comes from UsableBins alone: a swath whose bins say "nothing usable" leaves
  // the grid smaller.
  source.usable = [&](int s) {
    UsableBins u = UsableBinsOf(dr.canonical[s], o.turns);
    if (s == 2) u.per_ping.assign(u.per_ping.size(), {-1, -1, -1, -1});
    return u;
  };
  const std::vector<Mosaic> without_last = BuildMosaics(source, {dr.geos}, o);
  EXPECT_LT(static_cast<double>(without_last[0].grid.rows) * without_last[0].grid.cols,
            static_cast<double>(memory[0].grid.rows) * memory[0].grid.cols);
}

// A mosaic drawn band by band: every band's cells are BuildMosaic's, bit for bit (both blends,
// with and without sub-cells, bands one consistency cell high and larger, 1 and 3 threads, along
// DR with its turning pings and along the truth), the bands come in order and cover the grid
// once, the consistency numbers are BuildMosaic's, and each band loads only the pings it needs.
TEST(MosaicTest, BandsAreTheMosaicsCellsBitForBit) {
  const sim::SimulationResult r = sim::Simulate(sim::PresetOptions("small"));
  const Front truth = MakeFront(r.survey, r.survey.truth->trajectory);
  const Front dr = MakeFront(r.survey, Logged(r.survey));
  int pings = 0;
  for (const image::CanonicalSwath& c : dr.canonical) pings += c.intensity.rows;
  struct Case {
    Blend blend;
    double resolution_m, band_memory_mib;
    int threads;
    const Front* along;
  };
  const std::vector<Case> cases = {{Blend::kBestRange, 0.25, 0.0, 1, &dr},   {Blend::kBestRange, 0.25, 0.3, 3, &truth},
                                   {Blend::kBestRange, 0.5, 0.0, 3, &truth}, {Blend::kAverage, 0.25, 0.2, 1, &dr},
                                   {Blend::kAverage, 0.5, 0.05, 2, &dr},     {Blend::kBestRange, 0.25, 64.0, 2, &dr}};
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << (c.blend == Blend::kBestRange ? "best range" : "average") << ", "
                                      << c.resolution_m << " m, " << c.band_memory_mib << " MiB bands, " << c.threads
                                      << " threads, " << (c.along == &dr ? "DR" : "truth"));
    MosaicOptions o;
    o.blend = c.blend;
    o.resolution_m = c.resolution_m;
    o.band_memory_mib = c.band_memory_mib;
    o.threads = c.threads;
    const Mosaic whole = BuildMosaic(dr.canonical, c.along->geos, o);
    SwathSource source = InMemory(dr.canonical, o.turns);
    int64_t rows_loaded = 0;
    const auto load_pings = source.load_pings;
    source.load_pings = [&](int s, int begin, int end) {
      rows_loaded += end - begin;
      return load_pings(s, begin, end);
    };
    cv::Mat_<float> intensity(whole.grid.rows, whole.grid.cols, 123.0f);
    cv::Mat_<uchar> coverage(whole.grid.rows, whole.grid.cols, uchar{77});
    int next_row = 0, bands = 0;
    const Mosaic banded = DrawMosaicInBands(source, c.along->geos, o, [&](const MosaicBand& band) {
      ASSERT_EQ(band.row0, next_row);
      ASSERT_EQ(band.intensity.cols, whole.grid.cols);
      ASSERT_EQ(band.coverage.size(), band.intensity.size());
      band.intensity.copyTo(intensity.rowRange(band.row0, band.row0 + band.intensity.rows));
      band.coverage.copyTo(coverage.rowRange(band.row0, band.row0 + band.coverage.rows));
      next_row += band.intensity.rows;
      ++bands;
    });
    EXPECT_EQ(next_row, whole.grid.rows);
    EXPECT_TRUE(banded.intensity.empty());
    EXPECT_EQ(banded.grid.rows, whole.grid.rows);
    EXPECT_EQ(banded.grid.north_max_m, whole.grid.north_max_m);
    EXPECT_EQ(std::memcmp(intensity.data, whole.intensity.data, whole.intensity.total() * sizeof(float)), 0);
    EXPECT_EQ(cv::norm(coverage, whole.coverage, cv::NORM_INF), 0.0);
    EXPECT_GT(cv::countNonZero(whole.coverage >= 2), 1000);
    if (c.band_memory_mib == 0.0) {
      EXPECT_EQ(bands, (whole.grid.rows + whole.layer_factor - 1) / whole.layer_factor);  // 1 m bands
      // Each band loads its own pings, not the survey's: all bands together load the pings a
      // few times over (a swath's footprint is ~25 m high in a 1 m band), not bands x pings.
      EXPECT_LT(rows_loaded, static_cast<int64_t>(pings) * bands / 4) << bands << " bands";
    } else if (c.band_memory_mib == 64.0) {
      EXPECT_EQ(bands, 1);
    } else {
      EXPECT_GT(bands, 2);
    }
    // The consistency layers: the same numbers for each pair.
    const ConsistencyReport a = MeasureConsistency(whole, {}), b = MeasureConsistency(banded, {});
    EXPECT_EQ(a.mean_ncc, b.mean_ncc);
    ASSERT_EQ(a.pairs.size(), b.pairs.size());
    ASSERT_GT(a.scored_pairs, 0);
    for (size_t k = 0; k < a.pairs.size(); ++k) {
      EXPECT_EQ(a.pairs[k].ncc, b.pairs[k].ncc);
      EXPECT_EQ(a.pairs[k].shared_cells, b.pairs[k].shared_cells);
    }
    ASSERT_EQ(banded.layers.size(), whole.layers.size());
    for (size_t s = 0; s < whole.layers.size(); ++s) {  // every cell a swath sees, the same
      const SwathLayer &lw = whole.layers[s], &lb = banded.layers[s];
      int seen = 0;
      for (int row = 0; row < lw.cells.height; ++row)
        for (int col = 0; col < lw.cells.width; ++col) {
          if (lw.seen(row, col) == 0) continue;
          ++seen;
          const cv::Point at = cv::Point(col, row) + lw.cells.tl() - lb.cells.tl();
          ASSERT_TRUE(cv::Rect(cv::Point(), lb.cells.size()).contains(at)) << "swath " << s;
          EXPECT_EQ(lb.seen(at), lw.seen(row, col));
          EXPECT_EQ(lb.log_mean(at), lw.log_mean(row, col));
        }
      EXPECT_GT(seen, 1000) << "swath " << s;
    }
  }
  // Stopping: a band callback that throws stops the drawing there.
  int called = 0;
  MosaicOptions small_bands;
  small_bands.band_memory_mib = 0.0;
  EXPECT_THROW(DrawMosaicInBands(InMemory(dr.canonical, small_bands.turns), dr.geos, small_bands,
                                 [&](const MosaicBand&) {
                                   if (++called == 3) throw std::runtime_error("stop");
                                 }),
               std::runtime_error);
  EXPECT_EQ(called, 3);
  small_bands.band_memory_mib = -1.0;
  EXPECT_THROW(DrawMosaicInBands(InMemory(dr.canonical, small_bands.turns), dr.geos, small_bands, {}),
               std::invalid_argument);
}

// The overviews made band by band, the bands ending anywhere in an overview pixel's rows, are the
// pictures of the whole mosaic.
TEST(MosaicTest, OverviewsBandByBandArePicturesOfTheWholeMosaic) {
  Mosaic m;
  m.grid = {0.0, 0.0, 0.25, 1001, 302};
  m.intensity = cv::Mat_<float>(1001, 302);
  m.coverage = cv::Mat_<uchar>(1001, 302);
  for (int r = 0; r < m.grid.rows; ++r)
    for (int c = 0; c < m.grid.cols; ++c) {
      m.intensity(r, c) = (r * 7 + c * 3) % 13 == 0 ? std::nanf("") : 0.5f + static_cast<float>((r * c) % 17) * 0.1f;
      m.coverage(r, c) = static_cast<uchar>((r / 5 + c / 7) % 5);
    }
  for (const int max_size_px : {500, 2000}) {  // 3 x 3 cells per pixel, and one
    const cv::Mat whole = RenderMosaic(m, max_size_px), whole_coverage = RenderCoverage(m, max_size_px);
    for (const int band_rows : {1, 4, 7, 250, 1001}) {
      Overviews overviews(m.grid, max_size_px, 2);
      for (int row0 = 0; row0 < m.grid.rows; row0 += band_rows) {
        const int rows = std::min(band_rows, m.grid.rows - row0);
        overviews.Add({row0, m.intensity.rowRange(row0, row0 + rows), m.coverage.rowRange(row0, row0 + rows)});
      }
      const cv::Mat picture = overviews.RenderMosaic(), coverage = overviews.RenderCoverage();
      ASSERT_EQ(picture.size(), whole.size());
      EXPECT_EQ(cv::norm(picture, whole, cv::NORM_INF), 0.0) << band_rows << " rows per band, " << max_size_px;
      EXPECT_EQ(cv::norm(coverage, whole_coverage, cv::NORM_INF), 0.0) << band_rows << " rows per band";
    }
  }
  Overviews overviews(m.grid, 500);
  EXPECT_THROW(overviews.Add({4, m.intensity.rowRange(4, 8), m.coverage.rowRange(4, 8)}), std::invalid_argument);
  EXPECT_THROW(overviews.AddIntensity(0, cv::Mat_<float>(3, 301, 1.0f)), std::invalid_argument);
}

TEST(MosaicTest, TruthIsMoreConsistentThanDeadReckoningOnSmall) {
  const sim::SimulationResult r = sim::Simulate(sim::PresetOptions("small"));
  const Front truth = MakeFront(r.survey, r.survey.truth->trajectory);
  const Front dr = MakeFront(r.survey, Logged(r.survey));
  const double ncc_truth = MeasureConsistency(BuildMosaic(truth.canonical, truth.geos, {}), {}).mean_ncc;
  const double ncc_dr = MeasureConsistency(BuildMosaic(dr.canonical, dr.geos, {}), {}).mean_ncc;
  EXPECT_GT(ncc_truth, 0.3) << "DR " << ncc_dr;
  EXPECT_GT(ncc_truth, ncc_dr + 0.1);
}

TEST(FootprintTest, OverlapsOfTheSmallLawnmower) {
  const sim::SimulationResult r = sim::Simulate(sim::PresetOptions("small"));
  const Front f = MakeFront(r.survey, r.survey.truth->trajectory);
  image::FootprintOptions o;
  std::vector<std::vector<Eigen::Vector2d>> footprints;
  for (const image::SwathGeoreference& g : f.geos) footprints.push_back(image::SwathFootprint(g, o));
  const image::OverlapReport report = image::MeasureOverlaps(footprints, o);
  ASSERT_EQ(report.pairs.size(), 3u);
  // Straight parts: swaths are 2 x 40 m wide, lines 25 m apart: neighbours share 55 m of width,
  // lines 0 and 2 share 30 m, along ~90 m of line (plus turns).
  const image::SwathOverlap& p01 = report.pairs[0];
  const image::SwathOverlap& p02 = report.pairs[1];
  EXPECT_EQ(p01.swath_b, 1);
  EXPECT_EQ(p02.swath_b, 2);
  EXPECT_NEAR(p02.area_m2 / p01.area_m2, 30.0 / 55.0, 0.15);
  EXPECT_GT(p01.area_m2, 55.0 * 60.0);
  EXPECT_LT(p01.area_m2, 55.0 * 150.0);
  EXPECT_EQ(report.Overlapping(0.05).size(), 3u);
  EXPECT_EQ(report.Overlapping(0.9).size(), 0u);
}

}  // namespace
}  // namespace sss::mosaic
