#include "nnls.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include <cmath>
#include <stdexcept>

namespace anechoic {

namespace {
void checkShapes(const SmallMatrix& gram, const SmallVector& rhs, const char* who) {
    if (gram.rows() != gram.cols() || gram.rows() != rhs.size())
        throw std::invalid_argument(std::string(who) + ": the Gram matrix must be square and match the right-hand side");
}
}  // namespace

SmallVector leastSquaresGram(const SmallMatrix& gram, const SmallVector& rhs) {
    checkShapes(gram, rhs, "leastSquaresGram");
    if (gram.rows() == 0) return SmallVector();
    // LDLT is exact and cheap for the well-conditioned common case; a rank-deficient Gram
    // (a source with no energy, two identical delayed sources) falls back to an orthogonal solve.
    Eigen::LDLT<SmallMatrix> ldlt(gram);
    const double scale = gram.diagonal().cwiseAbs().maxCoeff();
    if (ldlt.info() == Eigen::Success && ldlt.isPositive() && scale > 0 &&
        ldlt.vectorD().minCoeff() > 1e-12 * scale)
        return ldlt.solve(rhs);
    if (scale == 0) return SmallVector::Zero(rhs.size());
    Eigen::CompleteOrthogonalDecomposition<SmallMatrix> cod(gram);
    cod.setThreshold(1e-12);
    return cod.solve(rhs);
}

SmallVector nonNegativeLeastSquaresGram(const SmallMatrix& gram, const SmallVector& rhs) {
    checkShapes(gram, rhs, "nonNegativeLeastSquaresGram");
    const int n = static_cast<int>(gram.rows());
    SmallVector x = SmallVector::Zero(n);
    if (n == 0) return x;
    const double scale = std::max(gram.diagonal().cwiseAbs().maxCoeff(), 1e-300);
    const double tolerance = 1e-13 * scale * std::max(1.0, std::sqrt(static_cast<double>(n)));
    bool passive[kMaxSmallSize] = {};
    // Solves the unconstrained problem on the passive set; zeros elsewhere.
    auto solvePassive = [&](SmallVector& z) {
        int indices[kMaxSmallSize];
        int count = 0;
        for (int j = 0; j < n; ++j)
            if (passive[j]) indices[count++] = j;
        SmallMatrix g(count, count);
        SmallVector b(count);
        for (int p = 0; p < count; ++p) {
            b(p) = rhs(indices[p]);
            for (int q = 0; q < count; ++q) g(p, q) = gram(indices[p], indices[q]);
        }
        const SmallVector solution = leastSquaresGram(g, b);
        z.setZero(n);
        for (int p = 0; p < count; ++p) z(indices[p]) = solution(p);
    };
    // Each outer step adds one variable; 3n steps bound the rare cycling on degenerate input.
    for (int outer = 0; outer < 3 * n + 3; ++outer) {
        const SmallVector gradient = rhs - gram * x;  // half the negative gradient
        int best = -1;
        for (int j = 0; j < n; ++j)
            if (!passive[j] && gradient(j) > tolerance && (best < 0 || gradient(j) > gradient(best))) best = j;
        if (best < 0) break;
        passive[best] = true;
        SmallVector z;
        for (int inner = 0; inner <= n; ++inner) {
            solvePassive(z);
            bool feasible = true;
            double alpha = 1.0;
            for (int j = 0; j < n; ++j)
                if (passive[j] && z(j) <= 0) {
                    feasible = false;
                    const double step = x(j) / (x(j) - z(j));
                    if (step < alpha) alpha = step;
                }
            if (feasible) break;
            x += alpha * (z - x);
            const double largest = std::max(1.0, x.cwiseAbs().maxCoeff());
            for (int j = 0; j < n; ++j)
                if (passive[j] && x(j) <= 1e-14 * largest) {
                    passive[j] = false;
                    x(j) = 0;
                }
            z = x;
        }
        x = z.cwiseMax(0.0);
    }
    return x;
}

double gramObjective(const SmallMatrix& gram, const SmallVector& rhs, const SmallVector& x) {
    return x.dot(gram * x) - 2.0 * rhs.dot(x);
}

}  // namespace anechoic
