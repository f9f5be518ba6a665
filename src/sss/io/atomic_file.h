#pragma once
// Atomic file output (STYLE.md rule 12): every file is written to a uniquely named temporary
// sibling, flushed to disk, then renamed over the destination, so a crash leaves either the old
// file or the new one, never half of one.

#include <filesystem>
#include <functional>
#include <memory>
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

// A file written atomically over time (e.g. band by band while the data is made): the caller
// writes temp_path(), a unique temporary sibling of `path` with its extension, then Commit()
// flushes it and renames it over `path` (as WriteFileAtomicallyWith). Destroyed without a Commit
// (an error on the way), it removes the temporary file: `path` is left as it was.
class AtomicFile {
 public:
  explicit AtomicFile(const std::filesystem::path& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& temp_path() const { return temp_path_; }
  // Throws sss::InputError naming path() when the temporary file is missing or cannot be flushed
  // or renamed (the temporary file is then removed by the destructor).
  void Commit();

 private:
  std::filesystem::path path_, temp_path_;
  bool committed_ = false;
};

// Defers the flushing of the files written atomically under `folder`, a folder that becomes
// visible only as a whole (the run folder's temporary sibling, renamed into place at the end):
// while this object lives, such a file is not flushed before its rename (which would keep its
// writer waiting for the disk) but right after it, on a thread of this object's own, so that the
// wait for the device overlaps the work still to do. Flush() waits for that thread, flushes
// every file once more itself (quick: nothing is left dirty; an error since, e.g. a file gone,
// names the file whatever the timing) and then their folders, once, before the caller makes the
// folder visible. A folder given up on an error is not flushed further (the destructor stops the
// thread after the file it is flushing). With `on_a_thread` false no thread is started and Flush()
// does all the flushing (e.g. for `--threads 1`). Thread-safe: files may be written on any thread.
class DeferredFlush {
 public:
  explicit DeferredFlush(const std::filesystem::path& folder, bool on_a_thread = true);
  ~DeferredFlush();
  DeferredFlush(const DeferredFlush&) = delete;
  DeferredFlush& operator=(const DeferredFlush&) = delete;

  // Flushes (fsync) every file written under the folder since the last Flush, then their folders.
  // Throws sss::InputError naming the file or folder that cannot be flushed.
  void Flush();
  // Files written under the folder and not yet flushed.
  size_t Pending() const;

  struct State;

 private:
  std::shared_ptr<State> state_;
};

// Flushes the folder `path` itself (fsync of its entries, e.g. after a rename into it). Throws
// sss::InputError naming `path` when it cannot.
void FlushFolder(const std::filesystem::path& path);

// Creates `path` and its parents if missing. Throws sss::InputError naming `path` and `where`
// (e.g. "--out") when it cannot: a file in the way, no permission.
void CreateOutputFolder(const std::filesystem::path& path, const std::string& where = "--out");

// A path in the same directory as `path` that no other call (in any process) returns, of the form
// "<dir>/.<filename>.<tag>-<unique><extension>". Nothing is created.
std::filesystem::path UniqueSiblingPath(const std::filesystem::path& path, std::string_view tag);

}  // namespace sss::io
