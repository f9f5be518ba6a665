#pragma once
// A hand-built lawnmower survey for the back-end tests: exact geometry, no images.

#include <vector>

#include "sss/core/survey.h"

namespace sss::slam {

// `lines` lines of `length_m`, `spacing_m` apart, joined by semicircular turns, one ping per
// metre and per second, each line and the first half of the following turn one swath.
std::vector<Trajectory> Lawnmower(int lines, double length_m, double spacing_m);

}  // namespace sss::slam
