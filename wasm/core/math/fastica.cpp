#include "fastica.hpp"

#include "pca.hpp"
#include "seeded_random.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <cmath>
#include <stdexcept>
#include <string>

namespace anechoic {

namespace {
// (W W^T)^{-1/2} W by the eigen-decomposition of the symmetric W W^T.
Eigen::MatrixXd symmetricOrthogonalise(const Eigen::MatrixXd& W) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(W * W.transpose());
    const Eigen::VectorXd inverseRoot = eig.eigenvalues().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    return eig.eigenvectors() * inverseRoot.asDiagonal() * eig.eigenvectors().transpose() * W;
}
}  // namespace

Eigen::MatrixXd FastIcaResult::reconstruction() const { return (weights * sources).colwise() + rowMeans; }

FastIcaResult fastIca(const Eigen::MatrixXd& X, const FastIcaOptions& options) {
    const int n = options.components;
    const Eigen::Index N = X.cols();
    if (n < 1 || n > X.rows() || n > N - 1)
        throw std::invalid_argument("fastIca: components " + std::to_string(n) + " must be between 1 and " +
                                    std::to_string(std::min<Eigen::Index>(X.rows(), N - 1)));
    if (!X.allFinite()) throw std::invalid_argument("fastIca: X has a value that is not finite");
    const PcaResult basis = pca(X, n);
    if (basis.singularValues(n - 1) <= 1e-12 * std::max(basis.singularValues(0), 1e-300))
        throw std::invalid_argument("fastIca: X has rank below " + std::to_string(n) + " after removing row means");
    // Whitened time courses: rows of sqrt(N) V_n^T, zero mean (rows of X are centred), identity covariance.
    Eigen::MatrixXd Z = basis.sources;
    for (int j = 0; j < n; ++j) Z.row(j) *= std::sqrt(static_cast<double>(N)) / basis.singularValues(j);

    SeededRandom random(options.seed);
    Eigen::MatrixXd W(n, n);
    for (Eigen::Index e = 0; e < W.size(); ++e) W.data()[e] = random.uniform(-1.0, 1.0);
    W = symmetricOrthogonalise(W);
    FastIcaResult result;
    for (int iteration = 1; iteration <= options.maxIterations; ++iteration) {
        const Eigen::MatrixXd Y = W * Z;
        const Eigen::MatrixXd G = Y.array().tanh().matrix();
        const Eigen::VectorXd meanDerivative = (1.0 - G.array().square()).rowwise().mean();
        Eigen::MatrixXd next = G * Z.transpose() / static_cast<double>(N) - meanDerivative.asDiagonal() * W;
        next = symmetricOrthogonalise(next);
        const double change = (1.0 - (next * W.transpose()).diagonal().cwiseAbs().array()).abs().maxCoeff();
        W = next;
        result.iterations = iteration;
        if (change < options.tolerance) {
            result.converged = true;
            break;
        }
    }
    result.unmixing = W;
    result.sources = W * Z;
    result.rowMeans = basis.rowMeans;
    const Eigen::MatrixXd centred = X.colwise() - result.rowMeans;
    // Least squares: the sources are orthonormal up to the factor N, so A = X S^T / N exactly.
    result.weights = centred * result.sources.transpose() / static_cast<double>(N);
    result.vaf = varianceAccountedFor(X, result.reconstruction());
    return result;
}

}  // namespace anechoic
