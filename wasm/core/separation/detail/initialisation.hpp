// Starts of the fit (step I and its alternatives) and sources regrown from a residual.
#pragma once

#include "detail/problem.hpp"

#include <vector>

namespace anechoic::detail {

// Restart r: 0 = greedy from the strongest rows; even r >= 2 = greedy from energy-drawn rows;
// odd r = the paper's step I (tau = 0 at r = 1, random delays after) with positive weights,
// random sources with signed ones. Normalised, with its row costs.
State initialise(const Problem& p, const SeparationOptions& options, int restart);

// The same model with the sources in `regrow` taken out and grown afresh, one after the other,
// from the residual the others leave.
State replaceSources(const Problem& p, const State& state, const std::vector<int>& regrow);

}  // namespace anechoic::detail
