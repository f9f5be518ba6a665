#pragma once
// The canonical transform (paper Sec. 3.1.2, after Xu et al., OCEANS 2023): every ping resampled
// from slant range to horizontal ground range with a fixed ground bin, and its intensity corrected
// so that the same seabed has the same intensity from any line and range:
//   I_canonical(ping, col) = I_raw(ping, r(col)) / cos^2(incidence) / gain(col)
// where cos(incidence) comes from the flat seabed (altitude) or the bathymetry, and gain is the
// swath's across-track gain curve (median over pings of the Lambertian-corrected intensity, which
// absorbs the beam pattern and TVG residuals), normalised to median 1.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sss/core/bathymetry.h"
#include "sss/core/sonar.h"
#include "sss/core/survey.h"
#include "sss/image/georeference.h"
#include "sss/image/masks.h"
#include "sss/image/ping_frame.h"

namespace sss::image {

enum class IntensityCorrection {
  kNone,                // resampling only
  kLambertian,          // divide by cos^2(incidence)
  kLambertianAndGain,   // and by the swath's across-track gain curve
};

struct CanonicalOptions {
  double ground_bin_m = 0.0;      // ground-range bin size, m; 0 = the raw slant bin size
  int ground_bins_per_side = 0;   // 0 = enough bins to reach max range
  SeabedModel seabed = SeabedModel::kFlat;  // kBathymetry needs the survey's grid
  IntensityCorrection correction = IntensityCorrection::kLambertianAndGain;
  double min_cos_incidence = 0.05;  // cos(incidence) is clamped here before dividing, 1
  int gain_smoothing_bins = 10;     // half width of the local quadratic fit smoothing the gain curve, bins
  double black_spreads = 3.0;       // 8-bit image: log intensity median - this x robust spread -> 0
  double white_spreads = 3.0;       // ... median + this x robust spread -> 255
  MaskOptions masks;
  int threads = 0;                  // 0 = all cores
  // Flat seabed: resample four bins at a time with AVX2 where the CPU has it (the same bits as
  // the scalar loop; false = the scalar loop everywhere, for tests and comparisons).
  bool simd = true;

  std::string Check() const;
};

struct CanonicalSwath {
  RangeAxis ground_axis;          // columns of the images below
  cv::Mat_<float> intensity;      // canonical intensity, ~1 on median seabed; NaN = no data
  cv::Mat_<uchar> mask;           // 255 = usable for matching (not nadir, outer, turn, glitch, no data)
  cv::Mat_<uchar> mask_with_turns;  // the same, but keeping turn pings (for mosaics)
  std::vector<double> gain;       // across-track gain per column (1 without gain correction)
  std::vector<uint8_t> turn_pings;    // 1 = masked as a turn
  std::vector<uint8_t> glitch_pings;  // 1 = masked as a glitch line
};

// The ground axis the options give for `sonar`.
RangeAxis CanonicalGroundAxis(const SonarDescription& sonar, const CanonicalOptions& options);

// Canonical images of `swath`, with geometry from `georeference` (which fixes the trajectory,
// the seabed model and the ground axis; see MakeCanonicalGeoreference).
CanonicalSwath MakeCanonical(const Swath& swath, const SonarDescription& sonar,
                             const SwathGeoreference& georeference, const CanonicalOptions& options);

// A picture of the canonical intensity: log intensity stretched to 0..255, median - black_spreads
// x robust spread -> 0 and median + white_spreads x spread -> 255, the levels taken from the usable
// pixels (`mask`, or `mask_with_turns` when `mask` was released) of every other ping; NaN -> 0.
// (For viewing: the matching makes its own image, match::MakeMatchingImage.)
cv::Mat_<uchar> Image8(const CanonicalSwath& canonical, const CanonicalOptions& options);

// The georeference MakeCanonical expects for `options`, along `trajectory`.
SwathGeoreference MakeCanonicalGeoreference(const Trajectory& trajectory, const SonarDescription& sonar,
                                            const CanonicalOptions& options,
                                            const BathymetryGrid* bathymetry = nullptr);

}  // namespace sss::image
