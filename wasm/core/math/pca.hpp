// Principal component analysis by truncated SVD: the linear baseline of the paper's Fig. 1.
#pragma once

#include <Eigen/Core>

namespace anechoic {

struct PcaResult {
    Eigen::MatrixXd sources;         // n x N: principal time courses (rows of V^T scaled by singular values)
    Eigen::MatrixXd weights;         // M x n: loadings (left singular vectors)
    Eigen::VectorXd rowMeans;        // M: removed before the decomposition, added back in reconstruction
    Eigen::VectorXd singularValues;  // all of them, descending
    double vaf = 0;                  // 1 - ||X - X^||^2 / ||X - row means||^2
    Eigen::MatrixXd reconstruction() const;
};

// X is M rows (trajectories) x N samples; n components, 1 <= n <= min(M, N).
PcaResult pca(const Eigen::MatrixXd& X, int n);

// The same decomposition with each source scaled to unit RMS over its samples and its weights
// scaled the other way, as the anechoic and FastICA sources are (X^ and vaf unchanged). A source
// of zero RMS is left as it is.
void scaleSourcesToUnitRms(PcaResult& result);

// Variance accounted for: 1 - ||X - Xhat||^2 / ||X - row means of X||^2.
double varianceAccountedFor(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Xhat);

}  // namespace anechoic
