#include "pca.hpp"

#include <Eigen/SVD>

#include <cmath>
#include <stdexcept>
#include <string>

namespace anechoic {

Eigen::MatrixXd PcaResult::reconstruction() const { return (weights * sources).colwise() + rowMeans; }

PcaResult pca(const Eigen::MatrixXd& X, int n) {
    const Eigen::Index rank = std::min(X.rows(), X.cols());
    if (n < 1 || n > rank)
        throw std::invalid_argument("pca: number of components " + std::to_string(n) + " must be between 1 and " +
                                    std::to_string(rank));
    PcaResult result;
    result.rowMeans = X.rowwise().mean();
    const Eigen::MatrixXd centred = X.colwise() - result.rowMeans;
    Eigen::BDCSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinU | Eigen::ComputeThinV);
    result.singularValues = svd.singularValues();
    result.weights = svd.matrixU().leftCols(n);
    result.sources = result.singularValues.head(n).asDiagonal() * svd.matrixV().leftCols(n).transpose();
    result.vaf = varianceAccountedFor(X, result.reconstruction());
    return result;
}

void scaleSourcesToUnitRms(PcaResult& result) {
    const Eigen::Index samples = result.sources.cols();
    for (Eigen::Index j = 0; j < result.sources.rows(); ++j) {
        const double rms =
            samples > 0 ? std::sqrt(result.sources.row(j).squaredNorm() / static_cast<double>(samples)) : 0.0;
        if (!(rms > 0)) continue;
        result.sources.row(j) /= rms;
        result.weights.col(j) *= rms;
    }
}

double varianceAccountedFor(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Xhat) {
    if (X.rows() != Xhat.rows() || X.cols() != Xhat.cols())
        throw std::invalid_argument("varianceAccountedFor: shapes differ");
    const double total = (X.colwise() - X.rowwise().mean()).squaredNorm();
    if (total == 0) return 1.0;
    return 1.0 - (X - Xhat).squaredNorm() / total;
}

}  // namespace anechoic
