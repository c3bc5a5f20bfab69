// The separation stage's shared ground: the data as the iterations read it (spectra, twiddle
// tables, the delay grid), the model being fitted, and the phasor arithmetic every step uses.
#pragma once

#include "portable_math.hpp"
#include "separation.hpp"
#include "small_solve.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <vector>

namespace anechoic::detail {

using cd = std::complex<double>;
using portable::kPi;
constexpr int kMaxSources = kMaxSmallSolve / 2;  // the Gauss-Newton system has 2 unknowns per source
static_assert(separationLimits().maxSources == kMaxSources, "the public limit is the buffers' size");

// Complex products written out: std::complex's operator* adds NaN/infinity recovery branches
// that cost more than the arithmetic in these short loops (same bits for finite values).
inline cd mul(cd u, cd v) {
    return {u.real() * v.real() - u.imag() * v.imag(), u.real() * v.imag() + u.imag() * v.real()};
}
// conj(u) v
inline cd mulConj(cd u, cd v) {
    return {u.real() * v.real() + u.imag() * v.imag(), u.real() * v.imag() - u.imag() * v.real()};
}

// e^{i angle} from the portable sine and cosine: the same bits in the native and the wasm build.
inline cd unitPhasor(double angle) { return {portable::portableCos(angle), portable::portableSin(angle)}; }

inline double wrapDelay(double tau, int period) {
    const double p = period;
    double w = std::fmod(tau, p);
    if (w > p / 2) w -= p;
    if (w <= -p / 2) w += p;
    return w;
}

inline int wrapIndex(long long d, int period) {
    const long long r = d % period;
    return static_cast<int>(r < 0 ? r + period : r);
}

// Everything about the data that the iterations read. Spectra are scaled by sqrt(2/P) so that a
// plain sum of Re(conj(u) v) over bins 1..K is the time-domain inner product (every such bin
// stands for itself and its mirror; DC and the bins above K are outside the model).
struct Problem {
    int rows = 0, period = 0, bins = 0, sources = 0;
    bool positive = false;
    bool bounded = false;
    double bound = 0;
    int threads = 1;
    int candidates = 3;
    std::vector<cd> spectra;     // rows x bins, bin k at column k - 1
    std::vector<double> energy;  // ||x_i||^2 over the period (the cost of zero weights)
    double totalVariance = 0;
    std::vector<double> omega;               // 2 pi k / P, k = 1..K
    std::vector<double> unitCos, unitSin;    // cos, sin of 2 pi m / P, m = 0..P-1
    std::vector<int> grid;                   // the integer delays the coarse search may visit
    std::vector<double> gridCos, gridSin;    // K x grid: cos, sin of w_k d
    std::vector<double> cycleCos, cycleSin;  // K x P: cos, sin of w_k d, d = 0..P-1
    const cd* row(int i) const { return spectra.data() + static_cast<std::ptrdiff_t>(i) * bins; }
};

struct State {
    std::vector<cd> S;  // sources x bins, scaled like the spectra
    Eigen::MatrixXd A, T;
    Eigen::VectorXd rowCost;
    double cost() const {
        double sum = 0;
        for (Eigen::Index i = 0; i < rowCost.size(); ++i) sum += rowCost(i);
        return sum;
    }
};

inline double clampDelay(const Problem& p, double tau) {
    if (p.bounded) return std::min(p.bound, std::max(-p.bound, tau));
    return wrapDelay(tau, p.period);
}

// e^{-i w_1 tau}: the table entry of the nearest integer delay times a Taylor series of the
// fractional rest (|w_1 f| <= pi / P; ten terms are exact to rounding for P >= 32). Cheaper than
// the portable sine and cosine in the inner loops, and as portable (only +, -, *).
inline cd delayPhasor(const Problem& p, double tau) {
    const int P = p.period;
    if (P < 32) return unitPhasor(-p.omega[0] * tau);
    const double whole = std::floor(tau + 0.5);
    const double x = -p.omega[0] * (tau - whole);
    const int m = wrapIndex(-static_cast<long long>(whole), P);
    const double x2 = x * x;
    const double cosRest = 1 - x2 / 2 * (1 - x2 / 12 * (1 - x2 / 30 * (1 - x2 / 56 * (1 - x2 / 90))));
    const double sinRest = x * (1 - x2 / 6 * (1 - x2 / 20 * (1 - x2 / 42 * (1 - x2 / 72 * (1 - x2 / 110)))));
    return mul(cd(p.unitCos[m], p.unitSin[m]), cd(cosRest, sinRest));
}

// out[j K + k] = e^{-i w_k tau_j} S_jk: the spectrum of s_j(t - tau_j). The powers of one
// portable phasor: K is small, so the recurrence loses only a few ulps.
void delaySources(const Problem& p, const cd* S, const double* tau, int count, cd* out);

// Least-squares weights (NNLS with positive weights) for the Gram matrix G and right side b;
// returns the objective a'G a - 2 b'a.
inline double solveWeights(const Problem& p, int n, const double* G, const double* b, double* a) {
    return p.positive ? smallNonNegativeLeastSquares(n, G, b, a) : smallLeastSquares(n, G, b, a);
}

// The DFT by the portable twiddle table (a few bins of short rows: cheaper than it sounds, and
// bit-identical across builds, unlike the library FFT whose twiddles come from std::exp).
Problem makeProblem(const Eigen::MatrixXd& centred, int bandLimit, const SeparationOptions& options);

inline double vafOf(const Problem& p, double cost) { return p.totalVariance > 0 ? 1.0 - cost / p.totalVariance : 1.0; }

}  // namespace anechoic::detail
