#pragma once
// The run folder (docs/formats.md): written into a temporary sibling folder that is renamed to
// its name only when everything is in it, so a run killed half-way leaves no folder that looks
// complete. The files written into it are flushed to the device by a thread of their own as
// they are renamed into it, and all of them are on the device before the folder's own rename
// (io::DeferredFlush), not each by its writer before its rename. An existing run folder (one
// holding run.json) or an empty folder is replaced; any other existing path is refused, so a run
// never deletes a folder that is not its own.

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sss::io {
class DeferredFlush;
}

namespace sss::pipeline {

struct RunResult;

class RunFolder {
 public:
  // Checks `out` and creates the temporary folder. Throws sss::InputError naming `out` when it
  // cannot be used (a file in the way, a non-run folder, no permission). `flush_on_a_thread`:
  // the files are flushed by a thread of their own as they are written (io::DeferredFlush), else
  // all at Commit() (no thread, e.g. for `--threads 1`).
  explicit RunFolder(const std::filesystem::path& out, bool flush_on_a_thread = true);
  // Removes the temporary folder unless Commit() succeeded.
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  // Where the files go until Commit().
  const std::filesystem::path& staging() const { return staging_; }
  // Flushes the files written into the temporary folder, then renames it to `out` (replacing an
  // earlier run folder there).
  void Commit();

 private:
  std::filesystem::path out_, staging_;
  std::unique_ptr<io::DeferredFlush> flush_;  // the staging folder's files
  bool committed_ = false;
};

// run.json's content (docs/formats.md).
nlohmann::json RunJson(const RunResult& result);

// One file of the run folder: its name, and what writes it (atomically) at a path. Tasks hold
// references to the RunResult: it must outlive them.
struct RunFileTask {
  std::string name;
  std::function<void(const std::filesystem::path&)> write;
};

// The run's files except the mosaics and run.json (trajectories, matches, loop closures, fix
// residuals, GIS layers), in the order WriteRunFiles lists them (the large GIS files last).
std::vector<RunFileTask> RunFileTasks(const RunResult& result);

// RunFileTasks' files written into `dir`, --threads at a time; returns their names.
std::vector<std::string> WriteRunFiles(const RunResult& result, const std::filesystem::path& dir);

}  // namespace sss::pipeline
