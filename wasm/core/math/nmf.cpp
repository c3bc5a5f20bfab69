#include "nmf.hpp"

#include "seeded_random.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace anechoic {

NmfResult nonNegativeFactorisation(const Eigen::MatrixXd& V, int rank, int iterations, std::uint64_t seed) {
    if (rank < 1)
        throw std::invalid_argument("nonNegativeFactorisation: rank " + std::to_string(rank) + " must be >= 1");
    if (V.size() == 0) throw std::invalid_argument("nonNegativeFactorisation: the matrix is empty");
    if (!V.allFinite() || V.minCoeff() < 0)
        throw std::invalid_argument("nonNegativeFactorisation: the matrix must be finite and non-negative");
    const Eigen::Index rows = V.rows(), cols = V.cols();
    SeededRandom random(seed);
    const double level = std::sqrt(std::max(V.mean(), 1e-300) / rank);
    NmfResult result;
    result.W.resize(rows, rank);
    result.H.resize(rank, cols);
    for (Eigen::Index i = 0; i < result.W.size(); ++i) result.W.data()[i] = level * (0.5 + random.uniform());
    for (Eigen::Index i = 0; i < result.H.size(); ++i) result.H.data()[i] = level * (0.5 + random.uniform());
    Eigen::MatrixXd& W = result.W;
    Eigen::MatrixXd& H = result.H;
    const double floor = 1e-16 * std::max(V.maxCoeff(), 1e-300);
    for (int iteration = 0; iteration < iterations; ++iteration) {
        // HALS: each column of W (row of H) is the exact non-negative minimiser given the others.
        const Eigen::MatrixXd VHt = V * H.transpose();
        const Eigen::MatrixXd HHt = H * H.transpose();
        for (int j = 0; j < rank; ++j) {
            if (HHt(j, j) <= 0) continue;
            W.col(j) = (W.col(j) + (VHt.col(j) - W * HHt.col(j)) / HHt(j, j)).cwiseMax(floor);
        }
        const Eigen::MatrixXd WtV = W.transpose() * V;
        const Eigen::MatrixXd WtW = W.transpose() * W;
        for (int j = 0; j < rank; ++j) {
            if (WtW(j, j) <= 0) continue;
            H.row(j) = (H.row(j) + (WtV.row(j) - WtW.row(j) * H) / WtW(j, j)).cwiseMax(floor);
        }
    }
    for (int j = 0; j < rank; ++j) {
        const double peak = H.row(j).maxCoeff();
        if (peak <= 0) continue;
        H.row(j) /= peak;
        W.col(j) *= peak;
    }
    const double norm = V.norm();
    result.relativeError = norm > 0 ? (V - W * H).norm() / norm : 0.0;
    return result;
}

}  // namespace anechoic
