#pragma once
// A canonical swath in one binary file: for holding swaths on disk between stages when a survey's
// canonical images do not fit in memory together (scratch files of one run, not an exchange
// format: the layout is this build's, native byte order).
//
// Layout: "SSSCAN01", then int32 rows, cols, bins_per_side, flags (bit 0: `mask` present, bit 1:
// `mask_with_turns` present), float64 bin_size_m; then intensity (float32, rows x cols, row-major),
// the masks present (uint8, rows x cols), gain (float64 x cols), turn_pings and glitch_pings
// (uint8 x rows). The 8-bit picture is not kept (image::Image8 makes it).

#include <filesystem>

#include "sss/image/canonical.h"

namespace sss::image {

// Throws std::runtime_error naming `path` when the file cannot be written in full (e.g. the
// disk is full).
void WriteCanonicalFile(const std::filesystem::path& path, const CanonicalSwath& canonical);

// Throws sss::InputError naming `path` and what was expected when the file is missing, not one of
// these files, or truncated.
CanonicalSwath ReadCanonicalFile(const std::filesystem::path& path);

// Pings [ping_begin, ping_end) of the file only (row 0 = ping ping_begin): the ground axis, the
// intensity and the masks present, without gain, turn_pings and glitch_pings (for drawing a
// mosaic band by band). Throws sss::InputError naming `path` as ReadCanonicalFile does (the
// file's size is checked against its header), and std::out_of_range naming the pings when they
// are not 0 <= ping_begin <= ping_end <= rows.
CanonicalSwath ReadCanonicalFileRows(const std::filesystem::path& path, int ping_begin, int ping_end);

}  // namespace sss::image
