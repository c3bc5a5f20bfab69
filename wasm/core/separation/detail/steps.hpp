// Step II of the fit (Omlor & Giese 2007, Eq. 7): (b) per row the delays and weights given the
// sources, (a) the source spectra given every row's weights and delays, and the normalisation
// of the model's ambiguities (shift, scale, sign) between iterations.
#pragma once

#include "detail/problem.hpp"

#include <vector>

namespace anechoic::detail {

constexpr char kExhaustiveSearch = 2;  // a row's entry in updateRows' search mask: also try every placement

// How one row's exhaustive search goes: every integer placement, every placement of each pair of
// sources (the others held), or none, whichever first keeps its work (placements x n^2) under
// kExhaustiveBudget. Signed weights only: with positive ones the beam search already places
// every row of the ground truth, and an NNLS per placement costs several times a least-squares
// solve (in wasm the polish of the paper-scale benchmark took 0.6 s instead of 0.1).
enum class ExhaustiveMode { None, AllPlacements, PairPlacements };
struct ExhaustivePlan {
    ExhaustiveMode mode = ExhaustiveMode::None;
    double work = 0;  // per row
};
ExhaustivePlan exhaustivePlan(const Problem& p);

// Step (b) over all rows: search[i] = 0 refines row i's delays continuously, 1 also runs the
// global integer search (`peaks` correlation peaks per source), kExhaustiveSearch also every
// placement. A row keeps its old parameters unless the new ones cost less. Returns the largest
// delay change.
double updateRows(const Problem& p, State& state, const std::vector<char>& search, int peaks);

// Step (a): per bin k, S(k) = argmin sum_i |x_i(k) - sum_j a_ij e^{-i w_k tau_ij} S_j(k)|^2,
// the n x n normal equations accumulated over rows in fixed chunks (same sums for any thread count).
void updateSources(const Problem& p, State& state);

// state.rowCost from the current sources, weights and delays.
void computeCosts(const Problem& p, State& state);

// The model is unchanged by s_j(t) -> s_j(t - c) with tau_ij -> tau_ij - c, by scaling s_j
// against a_.j and (without positivity) by a joint sign flip. Each source is centred on the
// middle of the shortest arc holding its delays (so a delay bound stays satisfied), scaled to
// unit RMS, and signed so that its weights sum to >= 0.
void normalise(const Problem& p, State& state);

}  // namespace anechoic::detail
