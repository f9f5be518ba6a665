#pragma once
// The survey folder (docs/formats.md):
//   SURVEY/
//     survey.json               metadata and the list of swaths
//     waterfalls/<name>.tif     32-bit float TIFF per swath: rows = pings, cols = 2*bins_per_side
//     navigation.csv            logged DR navigation of all swaths (trajectory_csv.h)
//     truth/trajectory.csv      (with truth) true trajectory, same schema
//     truth/correspondences.csv (with truth) oracle correspondences (correspondences_csv.h)
//     truth/bathymetry.tif      (with a bathymetry grid) float TIFF, row 0 = grid row 0 (south)
// A write followed by a read reproduces every double and float sample exactly.

#include <filesystem>
#include <map>
#include <string>

#include "sss/core/survey.h"

namespace sss::io {

struct SurveyWriteOptions {
  // Extra text files written into the folder with the survey: relative path (no "..") ->
  // content, e.g. {"simulation.yaml", <the simulator's config>}. Default: none.
  std::map<std::string, std::string> extra_text_files;
};

// Writes `survey` as a survey folder at `dir`, atomically as a folder: everything is written into
// a temporary sibling folder which is then swapped in. An existing `dir` is replaced when it holds
// a survey.json or is empty; any other existing `dir` is refused with sss::InputError (so a typo
// never deletes unrelated data). Filesystem failures are sss::InputError naming the path.
// An inconsistent survey (waterfall size != ping count, non-finite values, duplicate or unsafe
// swath names, empty swaths, invalid sonar) is a caller bug: std::invalid_argument.
void WriteSurvey(const Survey& survey, const std::filesystem::path& dir,
                 const SurveyWriteOptions& options = {});

struct SurveyReadOptions {
  // Read the bathymetry grid (truth/bathymetry.tif) if the folder has one; false leaves
  // Survey::bathymetry empty (a flat-seabed run does not use it: on `campaign` it is 511 MB).
  bool bathymetry = true;
  int threads = 0;  // waterfalls decoded at once, 0 = all cores (the result is the same for any)
  // false: the waterfall files are checked to exist but not decoded (every Swath::waterfall stays
  // empty; ReadSurveyWaterfall reads one when it is needed), so that a run holds a few at a time.
  bool waterfalls = true;
};

// Reads and validates the survey folder at `dir`. Every problem (missing file, bad JSON, wrong
// key or type, inconsistent sizes, non-finite values, unordered times, correspondences outside
// the waterfalls) throws sss::InputError naming the file, the record or line, and the expectation.
Survey ReadSurvey(const std::filesystem::path& dir, const SurveyReadOptions& options = {});

// Swath `swath`'s waterfall of the survey folder at `dir`, read and validated as ReadSurvey does
// (its raw bins: the manifest's sonar). InputErrors as ReadSurvey's.
cv::Mat_<float> ReadSurveyWaterfall(const std::filesystem::path& dir, int swath);

}  // namespace sss::io
