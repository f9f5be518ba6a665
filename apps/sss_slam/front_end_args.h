#pragma once
// Options of the front end (canonical transform) shared by the commands that run it.

#include <CLI/CLI.hpp>

#include "sss/core/survey.h"
#include "sss/image/canonical.h"
#include "sss/image/georeference.h"

namespace sss::app {

struct FrontEndArgs {
  std::string seabed = "flat";  // flat | bathymetry
  image::CanonicalOptions canonical;
};

void AddFrontEndOptions(CLI::App& app, FrontEndArgs& args);

// Canonical options with the seabed model resolved against the survey (bathymetry needs a grid).
image::CanonicalOptions ResolveCanonicalOptions(const FrontEndArgs& args, const Survey& survey);

}  // namespace sss::app
