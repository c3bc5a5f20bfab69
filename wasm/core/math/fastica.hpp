// FastICA (Hyvarinen 1999) on the rows of X: temporal ICA, the paper's second linear baseline.
// The M rows are mixtures of n time courses; whitening by PCA keeps the top n components,
// then the symmetric fixed-point iteration with the log-cosh contrast (g = tanh) and symmetric
// orthogonalisation W <- (W W^T)^{-1/2} W finds the unmixing rotation. Weights are the least-squares
// fit of the rows on the ICA sources, so the reconstruction spans PCA's subspace (same VAF); the
// sources differ from PCA's in shape (maximally non-Gaussian instead of maximal variance).
#pragma once

#include <Eigen/Core>

#include <cstdint>

namespace anechoic {

struct FastIcaOptions {
    int components = 3;
    int maxIterations = 500;
    double tolerance = 1e-10;  // stop when max_j |1 - |<w_j, w_j_old>|| falls below this
    std::uint64_t seed = 1;    // the random initial rotation
};

struct FastIcaResult {
    Eigen::MatrixXd sources;   // n x N, zero mean, unit variance over the N samples
    Eigen::MatrixXd weights;   // M x n, least squares on the sources
    Eigen::MatrixXd unmixing;  // n x n orthogonal rotation of the whitened data
    Eigen::VectorXd rowMeans;
    double vaf = 0;  // 1 - ||X - X^||^2 / ||X - row means||^2
    int iterations = 0;
    bool converged = false;
    Eigen::MatrixXd reconstruction() const;
};

// 1 <= components <= min(M, N - 1) and the centred X must have at least that rank.
FastIcaResult fastIca(const Eigen::MatrixXd& X, const FastIcaOptions& options);

}  // namespace anechoic
