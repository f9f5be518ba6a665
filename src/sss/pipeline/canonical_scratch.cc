#include "sss/pipeline/canonical_scratch.h"

#include <atomic>
#include <stdexcept>
#include <string>
#include <system_error>

#include <unistd.h>

#include "sss/image/canonical_file.h"

namespace sss::pipeline {
namespace fs = std::filesystem;

namespace {

// A folder no other call (in any process) makes: <temp>/sss-slam-scratch-<pid>-<n>.
fs::path MakeScratchFolder() {
  static std::atomic<int> counter{0};
  std::error_code error;
  const fs::path temp = fs::temp_directory_path(error);
  if (error) throw std::runtime_error("no temporary directory for the canonical images: " + error.message());
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path folder =
        temp / ("sss-slam-scratch-" + std::to_string(getpid()) + "-" + std::to_string(counter.fetch_add(1)));
    if (fs::create_directory(folder, error)) return folder;
    if (error) throw std::runtime_error(folder.string() + ": cannot make the folder for the canonical images: " +
                                        error.message());
  }
  throw std::runtime_error((temp / "sss-slam-scratch-*").string() + ": no free folder name");
}

}  // namespace

CanonicalScratch::CanonicalScratch(int swaths, mosaic::TurnPings turns)
    : folder_(MakeScratchFolder()), turns_(turns), usable_(swaths), files_(swaths) {}

CanonicalScratch::~CanonicalScratch() {
  std::error_code ignored;  // a folder that cannot be removed is left behind, never thrown from here
  fs::remove_all(folder_, ignored);
}

void CanonicalScratch::Put(int s, const image::CanonicalSwath& canonical) {
  const fs::path file = folder_ / ("swath_" + std::to_string(s) + ".canonical");
  image::WriteCanonicalFile(file, canonical);
  mosaic::UsableBins usable = mosaic::UsableBinsOf(canonical, turns_);
  const double bytes = static_cast<double>(canonical.intensity.total()) *
                       (sizeof(float) + (canonical.mask.empty() ? 0 : 1) + (canonical.mask_with_turns.empty() ? 0 : 1));
  std::lock_guard<std::mutex> lock(mutex_);
  usable_.at(s) = std::move(usable);
  files_.at(s) = file;
  bytes_ += bytes;
}

mosaic::SwathSource CanonicalScratch::Source() const {
  mosaic::SwathSource source;
  source.swaths = static_cast<int>(files_.size());
  source.usable = [this](int s) { return usable_.at(s); };
  source.load = [this](int s) {
    if (files_.at(s).empty()) throw std::logic_error("CanonicalScratch: swath " + std::to_string(s) + " was not put");
    return std::make_shared<const image::CanonicalSwath>(image::ReadCanonicalFile(files_[s]));
  };
  source.load_pings = [this](int s, int ping_begin, int ping_end) {
    if (files_.at(s).empty()) throw std::logic_error("CanonicalScratch: swath " + std::to_string(s) + " was not put");
    return std::make_shared<const image::CanonicalSwath>(image::ReadCanonicalFileRows(files_[s], ping_begin, ping_end));
  };
  return source;
}

double CanonicalScratch::bytes_written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bytes_;
}

double CanonicalImageBytes(const Survey& survey, const RangeAxis& ground_axis, bool both_masks) {
  return static_cast<double>(survey.NumPings()) * ground_axis.NumColumns() * (sizeof(float) + (both_masks ? 2 : 1));
}

}  // namespace sss::pipeline
