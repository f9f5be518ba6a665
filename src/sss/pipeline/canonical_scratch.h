#pragma once
// Canonical images held on disk between the matching and the mosaics, for surveys whose images do
// not fit in memory together: one file per swath (image/canonical_file.h) in a private folder
// under the system's temporary directory ($TMPDIR, else /tmp), removed with the object; each
// swath's UsableBins stay in memory (the mosaics' grids are sized before any swath is read back).

#include <filesystem>
#include <mutex>
#include <vector>

#include "sss/image/canonical.h"
#include "sss/mosaic/mosaic.h"

namespace sss::pipeline {

class CanonicalScratch {
 public:
  // `turns`: which mask the mosaics will draw (for the UsableBins). Throws std::runtime_error
  // naming the folder when it cannot be made.
  CanonicalScratch(int swaths, mosaic::TurnPings turns);
  ~CanonicalScratch();  // removes the folder and its files
  CanonicalScratch(const CanonicalScratch&) = delete;
  CanonicalScratch& operator=(const CanonicalScratch&) = delete;

  // Writes swath `s`'s images to disk. Calls for different swaths may run on different threads.
  void Put(int s, const image::CanonicalSwath& canonical);
  // The swaths for mosaic::BuildMosaics: each read back from disk when it is drawn (every swath
  // must have been Put); for mosaic::DrawMosaicInBands, the pings each band needs.
  mosaic::SwathSource Source() const;

  const std::filesystem::path& folder() const { return folder_; }
  double bytes_written() const;  // so far

 private:
  std::filesystem::path folder_;
  mosaic::TurnPings turns_;
  std::vector<mosaic::UsableBins> usable_;
  std::vector<std::filesystem::path> files_;  // empty until Put
  mutable std::mutex mutex_;
  double bytes_ = 0.0;
};

// Bytes of the canonical images the run holds from the matching to the mosaics (intensity and one
// mask per pixel; `both_masks` when the mosaics leave turns out and keep `mask` too).
double CanonicalImageBytes(const Survey& survey, const RangeAxis& ground_axis, bool both_masks);

}  // namespace sss::pipeline
