// Small dense least squares with and without non-negativity, on the normal equations.
// The separation engine solves one such problem per row and candidate delay, so the
// matrices live on the stack (at most kMaxSmallSize unknowns) instead of the heap.
#pragma once

#include <Eigen/Core>

namespace anechoic {

constexpr int kMaxSmallSize = 32;
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxSmallSize, kMaxSmallSize>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxSmallSize, 1>;

// argmin_x x^T G x - 2 b^T x for a symmetric positive semi-definite G; when G is singular,
// a minimiser (the one of least norm on the null space).
SmallVector leastSquaresGram(const SmallMatrix& gram, const SmallVector& rhs);

// argmin_{x >= 0} x^T G x - 2 b^T x (Lawson-Hanson active set on the normal equations).
SmallVector nonNegativeLeastSquaresGram(const SmallMatrix& gram, const SmallVector& rhs);

// The value x^T G x - 2 b^T x, i.e. ||y - A x||^2 - ||y||^2 when G = A^T A and b = A^T y.
double gramObjective(const SmallMatrix& gram, const SmallVector& rhs, const SmallVector& x);

}  // namespace anechoic
