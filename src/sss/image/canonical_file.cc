#include "sss/image/canonical_file.h"

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include "sss/core/error.h"

namespace sss::image {
namespace {

constexpr char kMagic[8] = {'S', 'S', 'S', 'C', 'A', 'N', '0', '1'};
constexpr int32_t kHasMask = 1, kHasMaskWithTurns = 2;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

struct Header {
  char magic[8];
  int32_t rows, cols, bins_per_side, flags;
  double bin_size_m;
};

// The header of the open file `f`, checked.
Header ReadHeader(std::FILE* f, const std::filesystem::path& path) {
  Header h{};
  if (std::fread(&h, 1, sizeof h, f) != sizeof h)
    throw InputError(path.string(), "header", "the file ends early: expected a " + std::to_string(sizeof h) + "-byte header");
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0)
    throw InputError(path.string(), "header", "not a canonical image file (expected the magic SSSCAN01)");
  if (h.rows < 0 || h.cols < 0 || h.bins_per_side < 0 || h.cols != 2 * h.bins_per_side || !(h.bin_size_m > 0.0))
    throw InputError(path.string(), "header", "expected rows, cols = 2 x bins_per_side >= 0 and a bin size > 0");
  return h;
}

// The bytes of a file with header `h`.
uint64_t FileBytes(const Header& h) {
  const uint64_t pixels = static_cast<uint64_t>(h.rows) * static_cast<uint64_t>(h.cols);
  const int masks = ((h.flags & kHasMask) ? 1 : 0) + ((h.flags & kHasMaskWithTurns) ? 1 : 0);
  return sizeof(Header) + pixels * (sizeof(float) + masks) + static_cast<uint64_t>(h.cols) * sizeof(double) +
         2 * static_cast<uint64_t>(h.rows);
}

}  // namespace

void WriteCanonicalFile(const std::filesystem::path& path, const CanonicalSwath& c) {
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(path.string() + ": cannot write the canonical image (" + what + ")");
  };
  File f(std::fopen(path.c_str(), "wb"));
  if (!f) fail(std::strerror(errno));
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.rows = c.intensity.rows;
  h.cols = c.intensity.cols;
  h.bins_per_side = c.ground_axis.bins_per_side;
  h.flags = (c.mask.empty() ? 0 : kHasMask) | (c.mask_with_turns.empty() ? 0 : kHasMaskWithTurns);
  h.bin_size_m = c.ground_axis.bin_size_m;
  if (c.gain.size() != static_cast<size_t>(h.cols) || c.turn_pings.size() != static_cast<size_t>(h.rows) ||
      c.glitch_pings.size() != static_cast<size_t>(h.rows))
    throw std::invalid_argument("WriteCanonicalFile: gain, turn_pings and glitch_pings must match the image");
  auto put = [&](const void* data, size_t bytes) {
    if (bytes > 0 && std::fwrite(data, 1, bytes, f.get()) != bytes) fail("a short write: is the disk full?");
  };
  auto put_mat = [&](const cv::Mat& m) {
    for (int r = 0; r < m.rows; ++r) put(m.ptr(r), m.cols * m.elemSize());
  };
  put(&h, sizeof h);
  put_mat(c.intensity);
  if (h.flags & kHasMask) put_mat(c.mask);
  if (h.flags & kHasMaskWithTurns) put_mat(c.mask_with_turns);
  put(c.gain.data(), c.gain.size() * sizeof(double));
  put(c.turn_pings.data(), c.turn_pings.size());
  put(c.glitch_pings.data(), c.glitch_pings.size());
  if (std::fflush(f.get()) != 0) fail(std::strerror(errno));
  if (std::fclose(f.release()) != 0) fail(std::strerror(errno));
}

CanonicalSwath ReadCanonicalFile(const std::filesystem::path& path) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw InputError(path.string(), "", std::string("cannot open the canonical image: ") + std::strerror(errno));
  auto get = [&](void* data, size_t bytes, const char* what) {
    if (bytes > 0 && std::fread(data, 1, bytes, f.get()) != bytes)
      throw InputError(path.string(), what, "the file ends early: expected " + std::to_string(bytes) + " more bytes");
  };
  const Header h = ReadHeader(f.get(), path);
  CanonicalSwath c;
  c.ground_axis = {h.bins_per_side, h.bin_size_m};
  auto get_mat = [&](auto& m, const char* what) {
    m.create(h.rows, h.cols);
    for (int r = 0; r < m.rows; ++r) get(m.ptr(r), m.cols * m.elemSize(), what);
  };
  get_mat(c.intensity, "intensity");
  if (h.flags & kHasMask) get_mat(c.mask, "mask");
  if (h.flags & kHasMaskWithTurns) get_mat(c.mask_with_turns, "mask_with_turns");
  c.gain.resize(h.cols);
  get(c.gain.data(), c.gain.size() * sizeof(double), "gain");
  c.turn_pings.resize(h.rows);
  get(c.turn_pings.data(), c.turn_pings.size(), "turn_pings");
  c.glitch_pings.resize(h.rows);
  get(c.glitch_pings.data(), c.glitch_pings.size(), "glitch_pings");
  if (std::fgetc(f.get()) != EOF) throw InputError(path.string(), "", "expected the end of the file after glitch_pings");
  return c;
}

CanonicalSwath ReadCanonicalFileRows(const std::filesystem::path& path, int ping_begin, int ping_end) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw InputError(path.string(), "", std::string("cannot open the canonical image: ") + std::strerror(errno));
  const Header h = ReadHeader(f.get(), path);
  std::error_code error;
  const uintmax_t size = std::filesystem::file_size(path, error);
  if (error || size != FileBytes(h))
    throw InputError(path.string(), "",
                     "expected " + std::to_string(FileBytes(h)) + " bytes for its header's " + std::to_string(h.rows) +
                         " x " + std::to_string(h.cols) + " pixels, the file has " +
                         (error ? error.message() : std::to_string(size)));
  if (ping_begin < 0 || ping_begin > ping_end || ping_end > h.rows)
    throw std::out_of_range("ReadCanonicalFileRows: pings [" + std::to_string(ping_begin) + ", " +
                            std::to_string(ping_end) + ") of a file of " + std::to_string(h.rows));
  CanonicalSwath c;
  c.ground_axis = {h.bins_per_side, h.bin_size_m};
  const uint64_t pixels = static_cast<uint64_t>(h.rows) * static_cast<uint64_t>(h.cols);
  uint64_t offset = sizeof(Header);  // of the matrix read next
  auto get_rows = [&](auto& m, size_t element, const char* what) {
    m.create(ping_end - ping_begin, h.cols);
    const uint64_t at = offset + static_cast<uint64_t>(ping_begin) * h.cols * element;
    const size_t bytes = static_cast<size_t>(m.rows) * h.cols * element;
    if (bytes > 0 && (fseeko(f.get(), static_cast<off_t>(at), SEEK_SET) != 0 ||
                      std::fread(m.data, 1, bytes, f.get()) != bytes))
      throw InputError(path.string(), what, "cannot read pings " + std::to_string(ping_begin) + ".." +
                                                std::to_string(ping_end - 1) + ": " + std::strerror(errno));
    offset += pixels * element;
  };
  get_rows(c.intensity, sizeof(float), "intensity");
  if (h.flags & kHasMask) get_rows(c.mask, 1, "mask");
  if (h.flags & kHasMaskWithTurns) get_rows(c.mask_with_turns, 1, "mask_with_turns");
  return c;
}

}  // namespace sss::image
