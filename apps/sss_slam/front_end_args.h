#pragma once
// Options of the front end (canonical transform) shared by the commands that run it.

#include <CLI/CLI.hpp>

#include "sss/core/survey.h"
#include "sss/image/canonical.h"
#include "sss/image/georeference.h"
#include "sss/pipeline/run.h"

namespace sss::app {

using FrontEndArgs = pipeline::FrontEndOptions;

void AddFrontEndOptions(CLI::App& app, FrontEndArgs& args);

using pipeline::ResolveCanonicalOptions;

}  // namespace sss::app
