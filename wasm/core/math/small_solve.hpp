// Tiny dense solvers on plain arrays for the separation engine's inner loops: per row and
// candidate delay a least-squares problem with a handful of unknowns. Only IEEE +, -, *, / and
// sqrt in a fixed order, so the native and the wasm build give the same bits (Eigen's SIMD
// reductions sum in a different order on each target).
#pragma once

#include <complex>

namespace anechoic {

constexpr int kMaxSmallSolve = 32;

// x = argmin x^T G x - 2 b^T x for a symmetric positive semi-definite n x n G (row-major).
// A singular G gets a small ridge (1e-12, then 1e-9, 1e-6 of its largest diagonal), so the
// answer is always finite; G = 0 gives x = 0. Returns x^T G x - 2 b^T x.
double smallLeastSquares(int n, const double* G, const double* b, double* x);

// The same with x >= 0 (Lawson-Hanson active set, every sub-problem by smallLeastSquares).
double smallNonNegativeLeastSquares(int n, const double* G, const double* b, double* x);

// Complex Hermitian positive semi-definite n x n system N s = r (row-major), ridge as above.
void smallHermitianSolve(int n, const std::complex<double>* N, const std::complex<double>* r, std::complex<double>* s);

// x^T G x - 2 b^T x.
double smallObjective(int n, const double* G, const double* b, const double* x);

}  // namespace anechoic
