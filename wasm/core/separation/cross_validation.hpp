// Held-out VAF across trials: model order chosen on evidence. The trials are split into k folds;
// for each fold the sources are learned (separate) on the other trials' rows, then the held-out
// rows get only their own weights and delays (fitRowsToSources) against those fixed sources.
// Held-out VAF = 1 - sum over folds of ||X_out - X^_out||^2 / sum of ||X_out - row means||^2.
#pragma once

#include "separation.hpp"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace anechoic {

struct CrossValidationProgress {
    int sources = 0;
    int fold = 0;
    int step = 0;  // (n, fold) fits finished
    int steps = 0;
};

struct CrossValidationOptions {
    int folds = 5;
    int minSources = 1;
    int maxSources = 8;
    SeparationOptions separation;  // sources is set per n; progress of the inner fits is not used
    std::uint64_t seed = 1;        // the assignment of trials to folds
    std::function<bool(const CrossValidationProgress&)> progress;  // false cancels
};

struct CrossValidationResult {
    std::vector<int> sources;
    std::vector<double> trainingVaf;  // pooled over folds: each fold's training rows with its own fit
    std::vector<double> heldOutVaf;   // pooled over folds
    std::vector<int> foldOfTrial;     // per distinct trial id (sorted), its fold
    bool cancelled = false;           // the vectors then hold the n finished so far
};

// trialOfRow[i]: the trial (recording) of row i; rows of one trial are always held out together.
CrossValidationResult crossValidateSources(const Eigen::MatrixXd& X, const std::vector<int>& trialOfRow,
                                           const CrossValidationOptions& options);

}  // namespace anechoic
