// The paper's Fig. 1: VAF against the number of sources n for PCA, FastICA, the anechoic model
// and the anechoic model with positive weights, all on the same X and with the same VAF
// definition (1 - ||X - X^||^2 / ||X - row means||^2). The app runs it in its worker, so it
// reports progress and can be cancelled.
// Order: PCA for every n at once (one SVD), then n by n the other methods (FastICA, anechoic,
// anechoic positive for n, then for n + 1), so the curves grow from the left as cells finish;
// with warmStart FastICA's cells for every n first (they are quick), then the anechoic ones.
// With separation.threads > 1 (native) the cells run in parallel, one fit per thread; the table
// is identical for any thread count. With warmStart each anechoic method's cells from n = 2 (or
// minSources) on are one chain run on one thread: its first n cold, every further n warm-started
// from n - 1 (separateFrom); n = 1 is its own cold cell.
#pragma once

#include "separation.hpp"

#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

namespace anechoic {

enum class BaselineMethod { Pca, FastIca, Anechoic, AnechoicPositive };
const char* baselineMethodName(BaselineMethod method);  // "pca", "fastica", "anechoic", "anechoic-positive"

struct SweepProgress {
    BaselineMethod method = BaselineMethod::Pca;
    int sources = 0;
    int cell = 0;        // cells (method, n) finished so far
    int cells = 0;       // cells in the sweep
    int iteration = -1;  // iteration of the anechoic fit in progress; -1 when a cell has finished
    double vaf = 0;      // of the finished cell, or of the fit so far
};
// Returning false cancels: the cells finished so far are returned.
using SweepProgressCallback = std::function<bool(const SweepProgress&)>;

struct SweepOptions {
    int minSources = 1;
    int maxSources = separationLimits().sweepSources;
    std::vector<BaselineMethod> methods{BaselineMethod::Pca, BaselineMethod::FastIca, BaselineMethod::Anechoic,
                                        BaselineMethod::AnechoicPositive};
    SeparationOptions separation;  // for the anechoic fits (sources and positive are set per cell)
    // The anechoic fits' shortcuts (measured in docs/separation.md): stop a restart on a plateau
    // (SeparationOptions::stopOnPlateau), and fit n + 1 sources from the n-source fit plus the
    // residual's best new source instead of from separation.restarts cold starts.
    bool stopOnPlateau = false;
    bool warmStart = true;
    std::uint64_t fastIcaSeed = 1;
    SweepProgressCallback progress;  // called from one thread at a time (possibly not the caller's)
};

struct SweepResult {
    std::vector<int> sources;  // minSources..maxSources
    std::vector<BaselineMethod> methods;
    std::vector<std::vector<double>> vaf;  // [method][n - minSources]; NaN for a cell not run
    bool cancelled = false;
};

SweepResult baselineSweep(const Eigen::MatrixXd& X, const SweepOptions& options);

}  // namespace anechoic
