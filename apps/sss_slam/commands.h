#pragma once
// The sss-slam subcommands. Each registers its options on a CLI11 subcommand and returns the
// function that runs it (exit code 0 on success; errors are thrown and mapped in main).

#include <functional>

#include <CLI/CLI.hpp>

namespace sss::app {

using CommandRunner = std::function<int()>;

// Option validators with one-line messages: a number > 0, a number in [0, 1], a number >= 0
// (finite: not NaN, not inf).
const CLI::Validator& PositiveNumber();
const CLI::Validator& Fraction();
const CLI::Validator& NonNegativeNumber();

// `--threads N` (N > 0) also bounds OpenCV's own pool (its parallel loops in SIFT, the Gaussian
// blurs, ...), which otherwise takes every core; 0 leaves OpenCV's default (all cores).
void BoundLibraryThreads(int threads);

CommandRunner RegisterSimulate(CLI::App& app);
CommandRunner RegisterPreview(CLI::App& app);
CommandRunner RegisterCanonical(CLI::App& app);
CommandRunner RegisterMosaic(CLI::App& app);
CommandRunner RegisterMatch(CLI::App& app);
CommandRunner RegisterRun(CLI::App& app);
CommandRunner RegisterInfo(CLI::App& app);
CommandRunner RegisterImport(CLI::App& app);
CommandRunner RegisterExportXtf(CLI::App& app);
CommandRunner RegisterWriteXtf(CLI::App& app);
CommandRunner RegisterEvaluate(CLI::App& app);

}  // namespace sss::app
