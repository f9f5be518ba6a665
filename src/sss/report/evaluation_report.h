#pragma once
// RUN_DIR/report.html: one self-contained page (no network) for an evaluated run — Plotly.js
// embedded, the data inline, the mosaics as base64 PNGs. Plots: top-down trajectories (reference,
// DR, SLAM) with the loop closures as segments and the position fixes (used, rejected, ignored)
// as markers, ATE per ping, per-pair landmark consistency and match counts, the fixes'
// residuals along DR and SLAM (when the run had fixes); the DR and SLAM mosaics side by side; tables of headline numbers, configuration,
// stage timings and skipped metrics.
//
// The page checks itself: when every plot is drawn it writes "ok" (or the errors it caught,
// console errors included) into <pre id="sss-status">, which the browser test reads.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sss/core/survey.h"

namespace sss::report {

// Where plotly.min.js is: `explicit_path` if given, else $SSS_PLOTLY_JS, else the file found at
// build time (third_party/npm, installed by scripts/setup); empty when none exists.
std::string FindPlotlyJs(const std::string& explicit_path);

// Writes RUN_DIR/report.html atomically from `metrics` (metrics.json's content) and the
// trajectories; reads loop_closures.csv, fix_residuals.csv and mosaic_{dr,slam}.png from the run folder when there.
// Returns the line to print: "wrote PATH" or why the report was not written (no Plotly.js).
std::string WriteEvaluationReport(const std::filesystem::path& run_dir, const nlohmann::json& metrics,
                                  const std::optional<std::vector<Trajectory>>& reference,
                                  const std::vector<Trajectory>& dr, const std::vector<Trajectory>& slam,
                                  const std::string& plotly_path);

}  // namespace sss::report
