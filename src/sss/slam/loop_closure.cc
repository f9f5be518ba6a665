#include "sss/slam/loop_closure.h"

#include <array>
#include <utility>

namespace sss::slam {
namespace {

constexpr std::array<std::pair<ProblemOutcome, const char*>, 10> kNames = {{
    {ProblemOutcome::kAccepted, "accepted"},
    {ProblemOutcome::kNotConverged, "not_converged"},
    {ProblemOutcome::kNoCovariance, "no_covariance"},
    {ProblemOutcome::kDisagreementNotReduced, "disagreement_not_reduced"},
    {ProblemOutcome::kNoGeometry, "no_geometry"},
    {ProblemOutcome::kInconsistentWithDr, "inconsistent_with_dr"},
    {ProblemOutcome::kInconsistentWithPair, "inconsistent_with_pair"},
    {ProblemOutcome::kRejectedByGraph, "rejected_by_graph"},
    {ProblemOutcome::kPairInconsistentWithGraph, "pair_inconsistent_with_graph"},
    {ProblemOutcome::kTooUncertain, "too_uncertain"},
}};

}  // namespace

std::string OutcomeName(ProblemOutcome outcome) {
  for (const auto& [value, name] : kNames)
    if (value == outcome) return name;
  return "unknown";
}

bool OutcomeFromName(const std::string& name, ProblemOutcome* outcome) {
  for (const auto& [value, text] : kNames)
    if (name == text) {
      *outcome = value;
      return true;
    }
  return false;
}

}  // namespace sss::slam
