// Anechoic demixing (Omlor & Giese 2007): every row of X is a weighted sum of a few shared,
// band-limited periodic sources, each shifted by its own continuous delay:
//
//     x_i(t) = mean_i + sum_j a_ij s_j(t - tau_ij)
//
// Fit: restarts alternate two starts: a shift-invariant greedy one (each source the
// lag-aligned average of the rows' residuals, then subtracted) and, with positive weights, the
// paper's step I (NMF of the power spectra, Eq. 5, for |a_ij| and |S_j(w)|, tau = 0 or random),
// with signed weights random smooth sources. Step II alternates (a) the
// source spectra by per-frequency n x n least squares given weights and delays and (b) per row the
// delays and weights (Eq. 7): Gauss-Newton on the continuous delays with the weights re-solved
// exactly (least squares, or NNLS with positivity), and on scheduled rows (searchInterval) a
// global integer search on cross-correlation tables (beam search over the strongest peaks of each
// source's residual correlation, coordinate moves, a common shift of the row; the source lag
// tables are computed once per iteration, so every candidate costs O(n^2) lookups).
// A row only accepts a move that lowers its cost, and step (a) is an exact minimiser, so the cost
// never increases; the ambiguities (shift, scale, sign) are normalised every iteration.
// Before a fit stops, one wide search: every row over 8 peaks per source, and with signed weights
// the rows that stand out over every integer placement. A restart that converges or creeps tries source replacement
// (keep one source and regrow the others from its residual, or regrow one), kept only if it
// ends lower; those trials share one budget of maxIterations, so a restart runs at most
// 2 x maxIterations iterations. With signed weights the kept restart's outlier rows finally try
// every placement, and the fit is rerun if any moved. Signed fits need more restarts than positive ones (about 1
// blind start in 10 reaches the right basin on hard ground truth; 32 recover it in the tests).
// See docs/separation.md.
// Portability: all trigonometry comes from math/portable_math's sine/cosine and every sum runs in
// a fixed order without Eigen's SIMD paths, so native and wasm fits agree to the bit (the NMF
// start, Eigen-based, is the exception).
//
// VAF everywhere: 1 - ||X - X^||^2 / ||X - row means||^2 (row means are removed before the fit
// and added back in the reconstruction).
#pragma once

#include <Eigen/Core>

#include <complex>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace anechoic {

// Band-limited periodic source signals held as Fourier coefficients.
struct SourceSignals {
    int period = 0;  // samples per cycle of the fit (the data's N, or the zero-padded length)
    // count x (bandLimit + 1): S_j(k) = sum_t s_j(t) e^{-2 pi i k t / period}. Column 0 (DC) is
    // zero: rows are mean-removed, so a source mean is not identifiable.
    Eigen::MatrixXcd coefficients;

    int count() const { return static_cast<int>(coefficients.rows()); }
    int bandLimit() const { return static_cast<int>(coefficients.cols()) - 1; }
    // s_j(t) at any real t (in samples of the period), periodic.
    double value(int source, double t) const;
    // count x samplesPerCycle: s_j at t = u * period / samplesPerCycle, u = 0..samplesPerCycle-1.
    Eigen::MatrixXd sample(int samplesPerCycle) const;
};

struct FitProgress {
    int restart = 0;
    int iteration = 0;  // 0 = after the initialisation
    double cost = 0;    // ||X - X^||^2 over the fitted (possibly zero-padded) rows
    double vaf = 0;     // 1 - cost / ||X - row means||^2
};
// Called after every iteration; returning false cancels the fit (the best model so far is returned).
using ProgressCallback = std::function<bool(const FitProgress&)>;

// The fit's accepted ranges, the one copy every front end reads (the CLI's parser, the page's
// inputs through the limits() binding). 16 sources: the per-row Gauss-Newton step solves for a
// delay and a weight per source in fixed buffers of kMaxSmallSolve = 32 unknowns
// (math/small_solve.hpp); separate() refuses more (and more sources than rows).
struct SeparationLimits {
    int minSources = 1;
    int maxSources = 16;
    int sweepSources = 8;  // the VAF table (the paper's Fig. 1) refits n = 1..sweepSources
};
constexpr SeparationLimits separationLimits() { return {}; }

struct SeparationOptions {
    int sources = 3;
    bool positive = false;  // non-negative weights (NNLS), the paper's preferred variant
    int bandLimit = 0;      // harmonics 1..bandLimit kept; 0 = all below the Nyquist bin
    double maxDelay = -1;   // bound on |tau_ij| around each source's centre, in samples; < 0 = unbounded
    int restarts = 3;       // independent starts, best cost kept (signed weights: use about 32)
    std::uint64_t seed = 1;
    double tolerance = 1e-9;  // stop when the relative cost decrease of an iteration falls below this
    int maxIterations = 100;
    bool periodic = true;     // false: rows are zero-padded to twice their length (no wrap-around)
    int threads = 1;          // native only; the result is identical for any value
    int nmfIterations = 100;  // step I sweeps
    int delayCandidates = 3;  // cross-correlation peaks per source tried in the delay search
    int searchInterval = 4;   // the global delay search runs on every row in iterations 1-2, on rows
                              // above the median relative residual every searchInterval-th
                              // iteration, otherwise on clear outliers only (the other rows get
                              // the continuous refinement)
    // A restart (or source-replacement trial) that plateaus (less than 0.1 % relative gain over 25
    // iterations) and that no source replacement improves stops there instead of spending the
    // rest of maxIterations creeping (the Fig. 1 sweep's refits; the main fit keeps the default).
    bool stopOnPlateau = false;
    ProgressCallback progress;
};

enum class StopReason { Converged, IterationLimit, ExactFit, Cancelled };
const char* stopReasonName(StopReason reason);

struct IterationRecord {
    int iteration = 0;
    double cost = 0;
    double vaf = 0;
    double maxDelayChange = 0;  // largest |change| of a delay in this iteration's step (b), samples
    // >= 0: not one iteration but a source replacement after convergence (this source, and with
    // more than 2 sources possibly all but one, grown afresh from the residual of the others and
    // the fit rerun, kept because it ended lower); maxDelayChange is then the largest of that rerun.
    int replacedSource = -1;
};

struct SeparationResult {
    SourceSignals sources;           // unit RMS over the period
    Eigen::MatrixXd weights;         // M x n
    Eigen::MatrixXd delays;          // M x n, samples, fractional, within (-period/2, period/2]
    Eigen::VectorXd rowMeans;        // M
    Eigen::MatrixXd reconstruction;  // M x N
    double vaf = 0;
    Eigen::VectorXd vafPerRow;             // per row: 1 - ||x - x^||^2 / ||x - mean||^2 (1 for a constant row)
    double cost = 0;                       // ||X - X^||^2 on the N samples
    std::vector<IterationRecord> history;  // of the restart that was kept
    StopReason stopReason = StopReason::IterationLimit;
    int restartUsed = 0;
    std::vector<double> restartCosts;  // final fitted cost of each restart that ran (the kept one after its polish)
    int bandLimit = 0;
    int period = 0;
};

SeparationResult separate(const Eigen::MatrixXd& X, const SeparationOptions& options);

// One restart of separate() on its own, for running one fit's restarts in parallel elsewhere (the
// page's worker pool): its model in the fit's own scaling, its history and its state.
// separateRestarts() keeps the best of them and polishes it as separate() does, so that
//   separateRestarts(X, o, {separateRestart(X, o, 0), ..., separateRestart(X, o, o.restarts - 1)})
// is separate(X, o) bit for bit, whichever process computed which restart. A restart the
// progress callback cancelled has stop == Cancelled; separateRestarts() then ends there, as
// separate() does (the fits after it may be left out).
struct RestartFit {
    int restart = 0;
    int period = 0;            // of the fit (N, or 2N for zero-padded rows)
    Eigen::MatrixXcd spectra;  // sources x band-limited bins 1..bandLimit, the fit's own scaling
    Eigen::MatrixXd weights, delays;
    Eigen::VectorXd rowCost;  // per row, over the fit's period
    std::vector<IterationRecord> history;
    StopReason stop = StopReason::IterationLimit;
    bool plateau = false;  // it stopped on a plateau
    int budget = 0;        // source-replacement iterations it had left
};
RestartFit separateRestart(const Eigen::MatrixXd& X, const SeparationOptions& options, int restart);
SeparationResult separateRestarts(const Eigen::MatrixXd& X, const SeparationOptions& options,
                                  const std::vector<RestartFit>& restarts);

// A fit of one source more than `previous` (a fit of the same X with the same options but
// previous.sources.count() sources; options.sources must be that + 1), warm-started: the
// previous sources, weights and delays kept and the new source grown from the residual they
// leave (as the greedy start grows one), then step II, source replacement and the polish as in
// separate(), from this one start (options.restarts is not used). The start's cost is at most the
// previous fit's, and no step raises it, so the VAF does not fall with n. The Fig. 1 sweep's chain
// n -> n + 1 (SweepOptions::warmStart).
SeparationResult separateFrom(const Eigen::MatrixXd& X, const SeparationResult& previous,
                              const SeparationOptions& options);

struct RowFit {
    Eigen::MatrixXd weights, delays;
    Eigen::VectorXd rowMeans;
    Eigen::MatrixXd reconstruction;
    double vaf = 0;
    Eigen::VectorXd vafPerRow;
};

// Weights and delays of new rows given fixed sources (held-out trials, new recordings): the
// step (b) search alone (at least 8 cross-correlation peaks per source, then, with signed
// weights, every placement for the rows that still stand out). Uses positive, maxDelay,
// delayCandidates and threads of the options;
// X must have the sources' period (or half of it when the sources came from a non-periodic fit
// and options.periodic is false).
RowFit fitRowsToSources(const Eigen::MatrixXd& X, const SourceSignals& sources, const SeparationOptions& options);

// rowMeans_i + sum_j a_ij s_j(t - tau_ij) at t = 0..samples-1.
Eigen::MatrixXd reconstructRows(const SourceSignals& sources, const Eigen::MatrixXd& weights,
                                const Eigen::MatrixXd& delays, const Eigen::VectorXd& rowMeans, int samples);

// VAF of each row (1 for a row without variance).
Eigen::VectorXd vafPerRow(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Xhat);

// VAF of each group of rows: labels[i] in 0..G-1 (e.g. trial index or DoF index per row);
// result[g] = 1 - sum_{i in g} ||x_i - x^_i||^2 / sum_{i in g} ||x_i - mean_i||^2.
std::vector<double> vafByLabel(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Xhat, const std::vector<int>& labels);

}  // namespace anechoic
