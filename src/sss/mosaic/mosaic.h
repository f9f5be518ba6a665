#pragma once
// Geo-referenced mosaics: canonical swath images rendered onto one north-up ground grid along a
// trajectory (DR, truth or corrected), one layer per swath, blended into one picture; and a
// mosaic-consistency number that needs no ground truth.

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sss/image/canonical.h"
#include "sss/image/georeference.h"

namespace sss::mosaic {

enum class TurnPings {
  kInclude,  // turn pings are drawn (their geometry is as valid as any other ping's)
  kExclude,  // only pings usable for matching
};

enum class Blend {
  kBestRange,  // each cell takes the swath sample whose ground range is nearest the preferred one
  kAverage,    // each cell takes the mean of all swath samples
};

struct MosaicOptions {
  double resolution_m = 0.25;  // ground cell, m
  Blend blend = Blend::kBestRange;
  // kBestRange: preferred ground range as a share of the canonical image's max ground range
  // (far enough from nadir to be sharp, near enough to be bright), 0..1.
  double preferred_range_fraction = 0.35;
  TurnPings turns = TurnPings::kInclude;
  // Canonical columns per rasterised quad. On the flat seabed a ping's ground positions are
  // linear in ground range, so a wide quad is as exact as a narrow one and only trades the cost
  // per quad against the refinement steps its twist needs (32 against 8: about a fifth less
  // drawing CPU on `paper`; 64 against 32 about a tenth less again, 128 more: docs/results.md);
  // with bathymetry the quads follow the seabed, so they stay ~1 m wide.
  int columns_per_quad = 64;             // flat seabed
  int bathymetry_columns_per_quad = 8;   // SeabedModel::kBathymetry
  // Cells larger than this are the mean of sub-cells of at most this size, so a coarse mosaic
  // averages the data in each cell instead of sampling it at one point, m.
  double max_sample_spacing_m = 0.25;
  double margin_m = 2.0;     // grid margin around the footprints, m
  // Each swath is also kept as the mean log intensity of its mosaic cells on coarser cells of
  // this size (speckle averaged), for MeasureConsistency; rounded to whole mosaic cells, m.
  double consistency_cell_m = 1.0;
  int threads = 0;           // 0 = all cores
  // Draw four cells at a time with AVX2 where the CPU has it (the same bits as without; false:
  // the scalar loop only, for comparing the two).
  bool simd = true;
  // DrawMosaicInBands: a band has as many rows as make its accumulators this large (6 bytes per
  // sub-cell with the best-range blend, 10 averaging, and 1 per cell for the coverage), rounded
  // up to whole consistency cells; 0 = one consistency cell high, MiB.
  double band_memory_mib = 64.0;

  std::string Check() const;
};

// Cell (row, col) has its centre at north = north_max_m - (row + 0.5) * resolution_m,
// east = east_min_m + (col + 0.5) * resolution_m (row 0 is the northern edge).
struct GroundGrid {
  double north_max_m = 0.0;
  double east_min_m = 0.0;
  double resolution_m = 1.0;
  int rows = 0, cols = 0;
};

// One swath on the consistency cells: cell (r, c) of `log_mean` is consistency cell
// (cells.y + r, cells.x + c), made of the mosaic cells [row * factor, (row + 1) * factor) x
// [col * factor, ...). Outside `cells` the swath sees nothing.
struct SwathLayer {
  cv::Rect cells;
  cv::Mat_<float> log_mean;  // mean log intensity of the mosaic cells the swath sees; NaN = none
  cv::Mat_<uint16_t> seen;   // how many of the cell's factor x factor mosaic cells it sees
};

struct Mosaic {
  GroundGrid grid;
  cv::Mat_<float> intensity;           // blended canonical intensity; NaN = no data
  cv::Mat_<uchar> coverage;            // number of swaths seen in each cell
  int layer_factor = 1;                // mosaic cells per consistency cell side
  int layer_rows = 0, layer_cols = 0;  // size of the consistency grid (grid rows / factor, ...)
  std::vector<SwathLayer> layers;      // per swath
};

// A swath's usable pixels in short, enough to size a mosaic's grid without its images: per ping,
// the nearest and farthest usable ground bin of the mask a mosaic draws (mask_with_turns or mask,
// by `turns`), port then starboard; -1 where the side has none.
struct UsableBins {
  std::vector<std::array<int, 4>> per_ping;  // {port nearest, port farthest, starboard nearest, starboard farthest}
};
UsableBins UsableBinsOf(const image::CanonicalSwath& canonical, TurnPings turns);

// The swaths of BuildMosaics when they need not all be in memory at once (e.g. held on disk):
// how many, each one's UsableBins (for the grid, before any is drawn), and each one's canonical
// images, asked for once, in swath order, and let go as soon as it is drawn into every mosaic.
struct SwathSource {
  int swaths = 0;
  std::function<UsableBins(int swath)> usable;
  std::function<std::shared_ptr<const image::CanonicalSwath>(int swath)> load;
  // Optional, for DrawMosaicInBands: pings [ping_begin, ping_end) of a swath only (its ground
  // axis, intensity and masks, row 0 = ping_begin). Without it the bands take rows of `load`'s.
  std::function<std::shared_ptr<const image::CanonicalSwath>(int swath, int ping_begin, int ping_end)> load_pings;
};

// Pings [ping_begin, ping_end) of `canonical` as a swath of their own: the ground axis and the
// rows of the intensity and the masks, not copied (they share `canonical`'s pixels).
image::CanonicalSwath PingRows(const image::CanonicalSwath& canonical, int ping_begin, int ping_end);

// The swaths already in memory as a SwathSource (not owned: `canonical` must outlive it; their
// UsableBins are found once, here).
SwathSource InMemory(const std::vector<image::CanonicalSwath>& canonical, TurnPings turns);

// Renders every swath's usable canonical pixels (mask_with_turns or mask, by options.turns)
// along its georeference.
// Preconditions: canonical.size() == georeferences.size(), matching ping counts.
Mosaic BuildMosaic(const std::vector<image::CanonicalSwath>& canonical,
                   const std::vector<image::SwathGeoreference>& georeferences,
                   const MosaicOptions& options);

// The same canonical images along several trajectories (e.g. DR and SLAM) in one pass: each
// swath is rasterised for every mosaic while its canonical image is in cache, `threads` swaths
// at a time, and merged into its mosaic in swath order (so each mosaic equals BuildMosaic's).
// Memory: the mosaics plus one swath window per thread; no per-swath full-resolution layer. The
// mosaics' grids take memory only where swaths are drawn until they are finished (then their
// intensity is written everywhere: NaN where no swath is).
// `swath_drawn`, when given, is called (on the calling thread, in swath order) once swath s is in
// every mosaic; canonical[s] is not read after that, so the caller may release its images.
std::vector<Mosaic> BuildMosaics(const std::vector<image::CanonicalSwath>& canonical,
                                 const std::vector<std::vector<image::SwathGeoreference>>& georeferences,
                                 const MosaicOptions& options,
                                 const std::function<void(int swath)>& swath_drawn = {});
// The grid of the mosaic of `swaths` along `georeferences` (BuildMosaic's and DrawMosaicInBands').
GroundGrid MosaicGrid(const SwathSource& swaths, const std::vector<image::SwathGeoreference>& georeferences,
                      const MosaicOptions& options);

// The same from a SwathSource: the memory is the mosaics plus the swaths of one batch of
// `threads` jobs (one swath when two mosaics are drawn on two threads).
std::vector<Mosaic> BuildMosaics(const SwathSource& swaths,
                                 const std::vector<std::vector<image::SwathGeoreference>>& georeferences,
                                 const MosaicOptions& options,
                                 const std::function<void(int swath)>& swath_drawn = {});

// A band of a mosaic's rows as DrawMosaicInBands hands it over: mosaic rows
// [row0, row0 + intensity.rows) of the grid, every column.
struct MosaicBand {
  int row0 = 0;
  cv::Mat_<float> intensity;  // as Mosaic::intensity
  cv::Mat_<uchar> coverage;   // as Mosaic::coverage
};

// One mosaic drawn band by band (options.band_memory_mib), north to south, for surveys whose
// mosaic need not be in memory whole: each band is drawn from the pings whose quads reach it
// (SwathSource::load_pings, every swath in swath order) and handed to `band_done` (on the calling
// thread, in row order; it may throw to stop). Returns the mosaic without its pixels: the grid,
// the consistency grid and every swath's layer (MeasureConsistency gives BuildMosaic's numbers).
// Each band's cells are the cells of BuildMosaic's mosaic, bit for bit. Memory: one band's
// accumulators, one swath window and one range of pings per thread, and the layers (6 bytes per
// consistency cell of each swath's bounding box).
Mosaic DrawMosaicInBands(const SwathSource& swaths, const std::vector<image::SwathGeoreference>& georeferences,
                         const MosaicOptions& options, const std::function<void(const MosaicBand&)>& band_done);

// (The cell size is MosaicOptions::consistency_cell_m: the layers are kept on those cells.)
struct ConsistencyOptions {
  double min_cell_fill = 0.5;  // share of mosaic cells a consistency cell needs, 0..1
  int min_shared_cells = 50;   // pairs sharing fewer coarse cells are not scored

  std::string Check() const;
};

struct PairConsistency {
  int swath_a = 0, swath_b = 0;
  int shared_cells = 0;       // coarse cells both swaths see
  double shared_area_m2 = 0.0;
  double ncc = 0.0;           // normalised cross-correlation of log intensity, -1..1
};

struct ConsistencyReport {
  std::vector<PairConsistency> pairs;
  double mean_ncc = 0.0;  // over pairs, weighted by shared cells; higher = swaths agree better
  int scored_pairs = 0;
};

// How well overlapping swaths agree: NCC of the two swaths' log intensities over the cells they
// share. Speckle is independent between swaths and seabed texture is not, so the number rises
// when the trajectory puts the same seabed in the same cells.
ConsistencyReport MeasureConsistency(const Mosaic& mosaic, const ConsistencyOptions& options);

}  // namespace sss::mosaic
