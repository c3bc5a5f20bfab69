// The driver: which rows each iteration searches, step II iterated to convergence, source
// replacement after it, and the polish of the kept restart.
#include "detail/fit.hpp"

#include "detail/initialisation.hpp"
#include "detail/steps.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace anechoic::detail {

namespace {

constexpr int kReplacementRounds = 4;       // source replacements tried after convergence (each tries every source)
constexpr double kReplacementGain = 1e-6;   // relative cost decrease a replacement must bring to be kept
constexpr std::size_t kPlateauWindow = 25;  // iterations over which a fit must gain kPlateauGain (relative)
constexpr double kPlateauGain = 1e-3;
constexpr int kWidePeaks = 8;                  // peaks per source in the wide search before a fit stops
constexpr double kPolishShare = 0.1;           // of the restarts' work, the most the polish may spend
constexpr double kWorkPerRowIteration = 1000;  // one row's share of an iteration, in exhaustive work units (measured)
constexpr double kExactFit = 1e-26;            // an exact fit leaves only rounding: ||X||^2 * (a few ulps)^2

std::vector<char> rowsThatLookStuck(const Problem& p, const State& state, OutlierRule rule) {
    std::vector<char> flag(static_cast<std::size_t>(p.rows), 0);
    std::vector<double> relative(static_cast<std::size_t>(p.rows));
    for (int i = 0; i < p.rows; ++i) relative[i] = p.energy[i] > 0 ? state.rowCost(i) / p.energy[i] : 0.0;
    std::vector<double> sorted = relative;
    std::nth_element(sorted.begin(), sorted.begin() + p.rows / 2, sorted.end());
    const double threshold = rule.factor * sorted[p.rows / 2] + 1e-20;
    std::vector<std::pair<double, int>> outliers;
    for (int i = 0; i < p.rows; ++i)
        if (relative[i] > threshold) outliers.emplace_back(-relative[i], i);
    std::sort(outliers.begin(), outliers.end());
    const std::size_t cap = static_cast<std::size_t>(std::max(1.0, rule.share * p.rows));
    for (std::size_t r = 0; r < outliers.size() && r < cap; ++r) flag[outliers[r].second] = 1;
    return flag;
}

// Which rows get the global delay search this iteration: all in the first two, then in every
// searchInterval-th iteration those above the median relative residual (rows already at the
// common residual level sit in their basin), otherwise only clear outliers.
std::vector<char> rowsToSearch(const Problem& p, const State& state, int iteration, int interval, bool forced) {
    if (iteration <= 2) return std::vector<char>(static_cast<std::size_t>(p.rows), 1);
    if (forced || iteration % interval == 0) return rowsThatLookStuck(p, state, kAboveMedian);
    return rowsThatLookStuck(p, state, kClearOutliers);
}

// How much each source explains: the cost with its weights zeroed, minus the cost.
std::vector<double> sourceContributions(const Problem& p, const State& state) {
    std::vector<double> out(static_cast<std::size_t>(p.sources));
    for (int j = 0; j < p.sources; ++j) {
        State without = state;
        without.A.col(j).setZero();
        computeCosts(p, without);
        out[j] = without.cost() - state.cost();
    }
    return out;
}

// The replacement moves of one round, in the order they are tried: first keep one source (the
// most useful first) and regrow all the others, then regrow one source (the least useful first).
std::vector<std::vector<int>> replacementMoves(const Problem& p, const State& state) {
    const std::vector<double> contribution = sourceContributions(p, state);
    std::vector<int> order(static_cast<std::size_t>(p.sources));
    for (int j = 0; j < p.sources; ++j) order[j] = j;
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return contribution[x] < contribution[y]; });
    std::vector<std::vector<int>> moves;
    if (p.sources > 2)
        for (auto kept = order.rbegin(); kept != order.rend(); ++kept) {
            std::vector<int> regrow;
            for (int l : order)
                if (l != *kept) regrow.push_back(l);
            moves.push_back(regrow);
        }
    for (int j : order) moves.push_back({j});
    return moves;
}

// One round of source replacement: the moves tried in turn from `fit`, each a trial iterated
// within the remaining budget; the first that ends lower replaces the fit and is recorded as one
// history entry. Returns whether one was kept.
bool replaceOnce(Fit& fit) {
    const Problem& p = fit.context->problem;
    for (const std::vector<int>& move : replacementMoves(p, fit.state)) {
        if (fit.budget <= 0) break;
        Fit trial = fit.branch(replaceSources(p, fit.state, move));
        const double best = fit.cost();
        trial.iterate(fit.budget, best, true);
        fit.budget -= static_cast<int>(trial.history.size()) - 1;
        if (fit.context->cancelled) {
            fit.stop = StopReason::Cancelled;
            return false;
        }
        if (trial.cost() < best * (1 - kReplacementGain)) {
            double change = 0;
            for (const IterationRecord& record : trial.history) change = std::max(change, record.maxDelayChange);
            IterationRecord record{fit.history.back().iteration + 1, trial.cost(), vafOf(p, trial.cost()), change};
            record.replacedSource = move.front();
            fit.history.push_back(record);
            fit.state = std::move(trial.state);
            fit.stop = trial.stop;
            fit.plateau = trial.plateau;
            return true;
        }
    }
    return false;
}

}  // namespace

std::vector<char> rowsForExhaustiveSearch(const Problem& p, const State& state, OutlierRule rule, double budget) {
    const double work = exhaustivePlan(p).work;
    if (!(work > 0)) return std::vector<char>(static_cast<std::size_t>(p.rows), 0);
    const double affordable = std::max(1.0, std::floor(budget / work));
    std::vector<char> rows = rowsThatLookStuck(p, state, {rule.factor, std::min(rule.share, affordable / p.rows)});
    for (char& flag : rows) flag = flag ? kExhaustiveSearch : 0;
    return rows;
}

Fit::Fit(FitContext& context, int restart, State start)
    : context(&context), restart(restart), state(std::move(start)) {}

Fit Fit::branch(State trialState) const {
    Fit trial(*context, restart, std::move(trialState));
    trial.history.push_back(history.back());
    return trial;
}

StopReason Fit::iterate(int maxIterations, double reportFloor, bool watchPlateau) {
    const Problem& p = context->problem;
    const SeparationOptions& options = context->options;
    plateau = false;
    const std::size_t start = history.size();
    double cost = state.cost();
    const double exact = kExactFit * p.totalVariance;
    const int interval = std::max(1, options.searchInterval);
    const int first = history.empty() ? 0 : history.back().iteration;
    bool forceSearch = false;
    bool wide = false;  // this iteration is the wide search (see below)
    for (int iteration = 1; iteration <= maxIterations; ++iteration) {
        if (cost <= exact) return stop = StopReason::ExactFit;
        const bool searchIteration = iteration <= 2 || iteration % interval == 0 || forceSearch || wide;
        std::vector<char> search;
        if (wide) {
            search = rowsForExhaustiveSearch(p, state, kClearOutliers);
            for (char& flag : search) flag = flag ? flag : 1;
        } else {
            search = rowsToSearch(p, state, iteration, interval, forceSearch);
        }
        const double change = updateRows(p, state, search, wide ? std::max(p.candidates, kWidePeaks) : p.candidates);
        // Step (a) is an exact minimiser; the saved state only guards against a ridge-regularised
        // solve on a degenerate bin raising the cost.
        const std::vector<cd> previousS = state.S;
        const Eigen::VectorXd previousRowCost = state.rowCost;
        const double afterRows = state.cost();
        updateSources(p, state);
        computeCosts(p, state);
        if (state.cost() > afterRows) {
            state.S = previousS;
            state.rowCost = previousRowCost;
        }
        normalise(p, state);
        computeCosts(p, state);
        const double previous = cost;
        cost = state.cost();
        history.push_back({first + iteration, cost, vafOf(p, cost), change});
        const double reported = std::min(cost, reportFloor);
        if (options.progress && !options.progress({restart, first + iteration, reported, vafOf(p, reported)})) {
            context->cancelled = true;
            return stop = StopReason::Cancelled;
        }
        if (cost <= exact) return stop = StopReason::ExactFit;
        // Converged only when an iteration with the global search gained nothing.
        const bool stalled = previous - cost <= options.tolerance * previous;
        // Before stopping, one wide search: every row over more peaks, the outliers over every
        // placement (rows a few peaks miss hold the sources in a wrong basin).
        if (stalled && searchIteration) {
            if (wide) return stop = StopReason::Converged;
            wide = true;
            continue;
        }
        wide = false;
        forceSearch = stalled;
        if (watchPlateau && history.size() >= start + kPlateauWindow &&
            history[history.size() - kPlateauWindow].cost - cost <= kPlateauGain * cost) {
            plateau = true;
            return stop = StopReason::IterationLimit;
        }
    }
    return stop = StopReason::IterationLimit;
}

Fit runRestart(FitContext& context, int restart) {
    return runRestart(context, restart, initialise(context.problem, context.options, restart));
}

Fit runRestart(FitContext& context, int restart, State start) {
    const Problem& p = context.problem;
    const SeparationOptions& options = context.options;
    Fit fit(context, restart, std::move(start));
    const double cost = fit.cost();
    fit.history.push_back({0, cost, vafOf(p, cost), 0.0});
    if (options.progress && !options.progress({restart, 0, cost, vafOf(p, cost)})) {
        context.cancelled = true;
        fit.stop = StopReason::Cancelled;
        return fit;
    }
    fit.iterate(options.maxIterations, cost, true);
    // A converged fit can be a local minimum where two fitted sources share one true source and
    // another true source is spread over all of them (with signed weights especially, where a
    // sign flip plus a shift nearly reproduces a near-sinusoidal source). Source replacement
    // escapes it: the least useful source is grown afresh from the others' residual and the fit
    // rerun; the move is kept only if it ends lower. Each accepted move is one history record.
    // The replacement trials share one budget of options.maxIterations iterations, so a restart
    // costs at most twice its iteration cap.
    fit.budget = options.maxIterations;
    for (int round = 0;
         round < kReplacementRounds && fit.budget > 0 && (fit.stop == StopReason::Converged || fit.plateau); ++round)
        if (!replaceOnce(fit)) break;
    if (context.cancelled) return fit;
    // A plateau that no replacement improved: spend the rest of the budget where it is (unless
    // the options stop there).
    if (fit.plateau && !options.stopOnPlateau) {
        const int used = static_cast<int>(fit.history.size()) - 1;
        fit.iterate(std::max(0, options.maxIterations - used), fit.cost(), false);
    }
    return fit;
}

// The kept restart's rows that stand out (kPolishOutliers) try every placement, and if any moved
// the fit is rerun (at most a quarter of maxIterations, within the budget below); repeated while
// it gains. With the right sources, a few rows in a wrong delay basin otherwise stay there. The
// polish spends at most kPolishShare of the work the restarts did (counted in row iterations, so
// the result does not depend on the machine).
void polishKept(FitContext& context, double rowIterations, Fit& kept) {
    const Problem& p = context.problem;
    double budget = kPolishShare * rowIterations * kWorkPerRowIteration;
    const double iterationWork = p.rows * kWorkPerRowIteration;
    while (budget > 0 && !context.cancelled) {
        const std::vector<char> search = rowsForExhaustiveSearch(p, kept.state, kPolishOutliers, budget);
        const auto searched = std::count(search.begin(), search.end(), kExhaustiveSearch);
        if (searched == 0) return;
        budget -= static_cast<double>(searched) * exhaustivePlan(p).work;
        Fit polished = kept;
        const double before = polished.cost();
        const double change = updateRows(p, polished.state, search, std::max(p.candidates, kWidePeaks));
        if (!(polished.cost() < before * (1 - kReplacementGain))) return;
        updateSources(p, polished.state);
        normalise(p, polished.state);
        computeCosts(p, polished.state);
        // The polish pass is one iteration of the history (steps (b) and (a)).
        polished.history.push_back(
            {polished.history.back().iteration + 1, polished.cost(), vafOf(p, polished.cost()), change});
        const double affordable = std::floor(std::max(0.0, budget) / iterationWork);
        const int rerun = static_cast<int>(std::min<double>(context.options.maxIterations / 4, affordable));
        if (rerun > 0) polished.iterate(rerun, before, false);
        budget -= static_cast<double>(polished.history.size() - kept.history.size() - 1) * iterationWork;
        if (!(polished.cost() < before)) return;
        kept = std::move(polished);
    }
}

}  // namespace anechoic::detail
