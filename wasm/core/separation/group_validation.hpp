// Leave-one-group-out validation of the model order (groups = actors, in pipeline/validation):
// for each group k and each n, the sources are learned without group k's rows, then only group
// k's weights (and, for the anechoic model, delays) are fitted against those fixed sources:
//   anechoic: separate() on the other rows, fitRowsToSources() on group k's rows;
//   PCA:      the first n principal time courses of the other rows; group k's centred rows are
//             projected on them;
//   FastICA:  the n ICA sources of the other rows; group k's rows get least-squares weights on
//             them (the same subspace as PCA's, so the same held-out VAF up to rounding).
// Held-out VAF(n) = 1 - sum_k ||X_k - X^_k||^2 / sum_k ||X_k - row means||^2 (each row's own
// temporal mean). In-sample VAF(n) is the fit on all rows (the sweep's Fig. 1 value).
// Every (method, n, fold) is one cell computed on its own, on separation.threads threads, and
// the sums run in a fixed order afterwards: the result is bit-identical for any thread count, and
// for cells computed apart (groupValidationCell, e.g. by the page's workers) and joined
// (GroupValidationOptions::cells).
#pragma once

#include "baselines.hpp"
#include "separation.hpp"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace anechoic {

struct GroupValidationProgress {
    int cell = 0;   // cells finished
    int cells = 0;  // (method, n, fold or the in-sample fit) cells in all
};

// One cell's answer, as groupValidationCell computes it apart and leaveOneGroupOut joins it.
struct GroupValidationCell {
    int index = -1;  // 0..groupValidationCellCount() - 1
    // PCA: one per n (the in-sample VAF, or the fold's held-out residual ||X_k - X^_k||^2); else one.
    std::vector<double> values;
    Eigen::MatrixXd trainWeights, testWeights;  // an anechoic fold's weights at keepWeightsAt; else empty
};

struct GroupValidationOptions {
    int minSources = 1;
    int maxSources = 8;
    // Pca, FastIca, and Anechoic or AnechoicPositive (the latter sets positive weights).
    std::vector<BaselineMethod> methods{BaselineMethod::Pca, BaselineMethod::FastIca, BaselineMethod::Anechoic};
    SeparationOptions separation;  // sources and positive are set per cell; threads = cells in parallel
    std::uint64_t fastIcaSeed = 1;
    int keepWeightsAt = 0;  // n whose anechoic fold weights are kept (for classification); 0 = none
    std::function<bool(const GroupValidationProgress&)> progress;  // false cancels; one thread at a time
    // Every cell, computed elsewhere (groupValidationCell with these options), in any order: joined
    // instead of computed. Empty: leaveOneGroupOut computes them.
    std::vector<GroupValidationCell> cells;
};

// One fold's anechoic weights at keepWeightsAt: rows of X (ascending) and their weights.
struct FoldWeights {
    int group = 0;
    std::vector<int> trainRows, testRows;
    Eigen::MatrixXd trainWeights, testWeights;  // rows x n
};

struct GroupValidationResult {
    std::vector<int> sources;  // minSources..maxSources
    std::vector<BaselineMethod> methods;
    std::vector<std::vector<double>> inSampleVaf, heldOutVaf;  // [method][n - minSources]
    std::vector<int> groups;                                   // the distinct group ids, one fold each
    std::vector<FoldWeights> folds;                            // when keepWeightsAt is set
    bool cancelled = false;                                    // the vectors then hold NaN
};

// groupOfRow[i]: the group of row i (>= 0). Needs at least 2 groups; throws std::invalid_argument
// naming what is wrong.
GroupValidationResult leaveOneGroupOut(const Eigen::MatrixXd& X, const std::vector<int>& groupOfRow,
                                       const GroupValidationOptions& options);

// The cells leaveOneGroupOut computes for these arguments (throws as it does), and cell `index`
// of them alone: the anechoic cells first (largest n first: the slowest), then FastICA, then PCA.
int groupValidationCellCount(const Eigen::MatrixXd& X, const std::vector<int>& groupOfRow,
                             const GroupValidationOptions& options);
GroupValidationCell groupValidationCell(const Eigen::MatrixXd& X, const std::vector<int>& groupOfRow,
                                        const GroupValidationOptions& options, int index);

// The smallest n whose held-out VAF is within `tolerance` (0.005 = half a percentage point) of
// the best held-out VAF; -1 when no value is finite.
int smallestSufficientSources(const std::vector<int>& sources, const std::vector<double>& heldOutVaf,
                              double tolerance = 0.005);

}  // namespace anechoic
