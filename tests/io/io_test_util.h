#pragma once
// Shared fixtures for the sss::io tests: a scratch folder and a small synthetic survey.

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>

#include "common/input_error.h"
#include "sss/core/error.h"
#include "sss/core/survey.h"

namespace sss::io::testing {

// A fresh folder under the system temp dir, removed with everything inside at scope exit.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

struct SyntheticSurveyOptions {
  bool with_origin = true;      // set Survey::origin
  bool with_bathymetry = true;  // set Survey::bathymetry (3 x 4 grid)
  bool with_truth = true;       // set Survey::truth (trajectories + 3 correspondences)
  unsigned seed = 7;            // random values
};

// 2 swaths ("line_01" with 3 pings, "line_02" with 5), bins_per_side = 4, random values including
// negative, tiny (1e-300, denormal floats) and -0.0 ones.
Survey MakeSyntheticSurvey(const SyntheticSurveyOptions& options = {});

// Every double and float sample equal (==), waterfalls bit-identical, optional parts alike.
void ExpectSurveysEqual(const Survey& expected, const Survey& actual);

using sss::test::InputErrorMessage;

// Succeeds when `text` contains `part`.
::testing::AssertionResult Contains(const std::string& text, const std::string& part);

std::string ReadText(const std::filesystem::path& path);
void WriteText(const std::filesystem::path& path, const std::string& text);

}  // namespace sss::io::testing
