#pragma once
// The run folder (docs/formats.md): written into a temporary sibling folder that is renamed to
// its name only when everything is in it, so a run killed half-way leaves no folder that looks
// complete. An existing run folder (one holding run.json) or an empty folder is replaced; any
// other existing path is refused, so a run never deletes a folder that is not its own.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sss::pipeline {

struct RunResult;

class RunFolder {
 public:
  // Checks `out` and creates the temporary folder. Throws sss::InputError naming `out` when it
  // cannot be used (a file in the way, a non-run folder, no permission).
  explicit RunFolder(const std::filesystem::path& out);
  // Removes the temporary folder unless Commit() succeeded.
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  // Where the files go until Commit().
  const std::filesystem::path& staging() const { return staging_; }
  // Renames the temporary folder to `out` (replacing an earlier run folder there).
  void Commit();

 private:
  std::filesystem::path out_, staging_;
  bool committed_ = false;
};

// run.json's content (docs/formats.md).
nlohmann::json RunJson(const RunResult& result);

// The run's files except the mosaics and run.json (trajectories, matches, loop closures, fix
// residuals) into `dir`; returns their names.
std::vector<std::string> WriteRunFiles(const RunResult& result, const std::filesystem::path& dir);

}  // namespace sss::pipeline
