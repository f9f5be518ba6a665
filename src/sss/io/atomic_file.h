#pragma once
// Atomic file output (STYLE.md rule 12): every file is written to a uniquely named temporary
// sibling, flushed to disk, then renamed over the destination, so a crash leaves either the old
// file or the new one, never half of one.

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace sss::io {

// Writes `content` to `path` atomically. Throws sss::InputError naming `path` when the file
// cannot be written (e.g. the directory does not exist or is not writable).
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

// Like WriteFileAtomically, but the content is produced by `write`, which receives the temporary
// path and must create that file (returning false, or throwing, on failure). The temporary path
// keeps `path`'s extension, so encoders that choose the format by extension (cv::imwrite) work.
void WriteFileAtomicallyWith(
    const std::filesystem::path& path,
    const std::function<bool(const std::filesystem::path& temp_path)>& write);

// Creates `path` and its parents if missing. Throws sss::InputError naming `path` and `where`
// (e.g. "--out") when it cannot: a file in the way, no permission.
void CreateOutputFolder(const std::filesystem::path& path, const std::string& where = "--out");

// A path in the same directory as `path` that no other call (in any process) returns, of the form
// "<dir>/.<filename>.<tag>-<unique><extension>". Nothing is created.
std::filesystem::path UniqueSiblingPath(const std::filesystem::path& path, std::string_view tag);

}  // namespace sss::io
