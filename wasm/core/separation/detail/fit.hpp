// The fit's driver: step II iterated from a start until it converges, source replacement when it
// converges or creeps, the restarts, and the final polish of the kept restart's outlier rows.
#pragma once

#include "detail/problem.hpp"

#include <vector>

namespace anechoic::detail {

// What every fit of one separate() call shares: the problem, the options (their progress
// callback included) and whether the callback has cancelled.
struct FitContext {
    const Problem& problem;
    const SeparationOptions& options;
    bool cancelled = false;
};

// One line of fitting: the model, the history of its iterations, why it stopped, and the
// iterations left for its source-replacement trials. Trials branch from it and replace it only
// when they end lower.
class Fit {
public:
    Fit(FitContext& context, int restart, State start);

    // Step II until convergence or `maxIterations`; appends one record per iteration, numbered
    // on from the last record of the history. `reportFloor` caps the cost the progress callback
    // sees (a trial from a worse point reports the best model so far). With `watchPlateau`, it
    // also returns early (IterationLimit, plateau = true) once the cost has fallen by less than
    // kPlateauGain over the last kPlateauWindow iterations: a fit creeping through a shallow
    // valley, where a source replacement is worth trying before spending the rest.
    StopReason iterate(int maxIterations, double reportFloor, bool watchPlateau);

    // A trial from `trialState`: the same restart and context, its history starting at this
    // fit's last record.
    Fit branch(State trialState) const;

    double cost() const { return state.cost(); }

    FitContext* context;
    int restart;
    State state;
    std::vector<IterationRecord> history;
    StopReason stop = StopReason::IterationLimit;
    bool plateau = false;  // the last iterate stopped on a plateau
    int budget = 0;        // iterations the source-replacement trials may still spend
};

// One restart: its start (initialise(), or `start` when given: a warm start), step II, source
// replacement while it gains.
Fit runRestart(FitContext& context, int restart);
Fit runRestart(FitContext& context, int restart, State start);

// The kept restart's outlier rows try every placement, the fit rerun if any moved, within a
// share of the work the restarts did (`rowIterations`: their iterations x rows).
void polishKept(FitContext& context, double rowIterations, Fit& kept);

// Rows whose residual stands out are likely in a wrong delay basin: relative residual (row cost
// over row variance) above `factor` x the median row's, at most `share` of the rows, the worst first.
struct OutlierRule {
    double factor;
    double share;
};
constexpr OutlierRule kAboveMedian{1.0, 1.0};      // searched every searchInterval-th iteration
constexpr OutlierRule kClearOutliers{3.0, 0.05};   // searched in every iteration; exhaustively in the wide search
constexpr OutlierRule kPolishOutliers{2.0, 0.25};  // the kept restart's rows the polish places exhaustively
constexpr double kExhaustivePassBudget = 1e7;      // exhaustive work of one pass over all rows (~0.1 s)

// The rows of `rule` that get the exhaustive search, as many of the worst as `budget` (work
// units, see exhaustivePlan) allows, marked kExhaustiveSearch.
std::vector<char> rowsForExhaustiveSearch(const Problem& p, const State& state, OutlierRule rule,
                                          double budget = kExhaustivePassBudget);

}  // namespace anechoic::detail
