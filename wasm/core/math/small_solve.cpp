#include "small_solve.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace anechoic {

namespace {

void checkSize(int n, const char* who) {
    if (n < 0 || n > kMaxSmallSolve)
        throw std::invalid_argument(std::string(who) + ": size " + std::to_string(n) + " is outside 0.." +
                                    std::to_string(kMaxSmallSolve));
}

// Cholesky of G + ridge I; false when a pivot is not clearly positive. Sizes <= 6 (the
// separation engine's weights and Gauss-Newton systems) get a compile-time n, so the loops unroll:
// the same operations in the same order, hence the same bits.
template <int Fixed>
bool choleskySolveSized(int dynamicN, const double* G, double ridge, double scale, const double* b, double* x) {
    const int n = Fixed > 0 ? Fixed : dynamicN;
    double L[(Fixed > 0 ? Fixed * Fixed : kMaxSmallSolve * kMaxSmallSolve)];
    for (int j = 0; j < n; ++j) {
        double d = G[j * n + j] + ridge;
        for (int k = 0; k < j; ++k) d -= L[j * n + k] * L[j * n + k];
        if (!(d > 1e-13 * scale)) return false;
        const double pivot = std::sqrt(d);
        L[j * n + j] = pivot;
        for (int i = j + 1; i < n; ++i) {
            double v = G[i * n + j];
            for (int k = 0; k < j; ++k) v -= L[i * n + k] * L[j * n + k];
            L[i * n + j] = v / pivot;
        }
    }
    double y[kMaxSmallSolve];
    for (int i = 0; i < n; ++i) {
        double v = b[i];
        for (int k = 0; k < i; ++k) v -= L[i * n + k] * y[k];
        y[i] = v / L[i * n + i];
    }
    for (int i = n - 1; i >= 0; --i) {
        double v = y[i];
        for (int k = i + 1; k < n; ++k) v -= L[k * n + i] * x[k];
        x[i] = v / L[i * n + i];
    }
    return true;
}

bool choleskySolve(int n, const double* G, double ridge, double scale, const double* b, double* x) {
    switch (n) {
        case 1:
            return choleskySolveSized<1>(n, G, ridge, scale, b, x);
        case 2:
            return choleskySolveSized<2>(n, G, ridge, scale, b, x);
        case 3:
            return choleskySolveSized<3>(n, G, ridge, scale, b, x);
        case 4:
            return choleskySolveSized<4>(n, G, ridge, scale, b, x);
        case 5:
            return choleskySolveSized<5>(n, G, ridge, scale, b, x);
        case 6:
            return choleskySolveSized<6>(n, G, ridge, scale, b, x);
        default:
            return choleskySolveSized<0>(n, G, ridge, scale, b, x);
    }
}

}  // namespace

double smallObjective(int n, const double* G, const double* b, const double* x) {
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        double gx = 0;
        for (int k = 0; k < n; ++k) gx += G[i * n + k] * x[k];
        sum += x[i] * (gx - 2.0 * b[i]);
    }
    return sum;
}

double smallLeastSquares(int n, const double* G, const double* b, double* x) {
    checkSize(n, "smallLeastSquares");
    double scale = 0;
    for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(G[i * n + i]));
    if (scale > 0 && std::isfinite(scale))
        for (double ridge : {0.0, 1e-12, 1e-9, 1e-6})
            if (choleskySolve(n, G, ridge * scale, scale, b, x)) return smallObjective(n, G, b, x);
    for (int i = 0; i < n; ++i) x[i] = 0;
    return 0;
}

double smallNonNegativeLeastSquares(int n, const double* G, const double* b, double* x) {
    checkSize(n, "smallNonNegativeLeastSquares");
    // The common case: the unconstrained optimum is already feasible.
    const double unconstrained = smallLeastSquares(n, G, b, x);
    bool feasible = true;
    for (int i = 0; i < n; ++i) feasible = feasible && x[i] >= 0;
    if (feasible) return unconstrained;

    double scale = 1e-300;
    for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(G[i * n + i]));
    double bScale = 0;
    for (int i = 0; i < n; ++i) bScale = std::max(bScale, std::abs(b[i]));
    const double tolerance = 1e-13 * std::max(bScale, 1e-300);
    bool passive[kMaxSmallSolve] = {};
    for (int i = 0; i < n; ++i) x[i] = 0;
    double z[kMaxSmallSolve], g[kMaxSmallSolve * kMaxSmallSolve], h[kMaxSmallSolve], w[kMaxSmallSolve];
    int index[kMaxSmallSolve];
    auto solvePassive = [&]() {
        int m = 0;
        for (int j = 0; j < n; ++j)
            if (passive[j]) index[m++] = j;
        for (int u = 0; u < m; ++u) {
            h[u] = b[index[u]];
            for (int v = 0; v < m; ++v) g[u * m + v] = G[index[u] * n + index[v]];
        }
        smallLeastSquares(m, g, h, w);
        for (int j = 0; j < n; ++j) z[j] = 0;
        for (int u = 0; u < m; ++u) z[index[u]] = w[u];
    };
    // Each outer step frees one variable; 3n + 3 steps bound the rare cycling on degenerate input.
    for (int outer = 0; outer < 3 * n + 3; ++outer) {
        int best = -1;
        double bestGradient = tolerance;
        for (int j = 0; j < n; ++j) {
            if (passive[j]) continue;
            double gradient = b[j];  // half the negative gradient
            for (int k = 0; k < n; ++k) gradient -= G[j * n + k] * x[k];
            if (gradient > bestGradient) {
                bestGradient = gradient;
                best = j;
            }
        }
        if (best < 0) break;
        passive[best] = true;
        for (int inner = 0; inner <= n; ++inner) {
            solvePassive();
            double alpha = 2.0;
            for (int j = 0; j < n; ++j)
                if (passive[j] && z[j] <= 0) {
                    const double step = x[j] / (x[j] - z[j]);
                    if (step < alpha) alpha = step;
                }
            if (alpha == 2.0) break;  // feasible
            double largest = 1.0;
            for (int j = 0; j < n; ++j) {
                x[j] += alpha * (z[j] - x[j]);
                largest = std::max(largest, std::abs(x[j]));
            }
            for (int j = 0; j < n; ++j)
                if (passive[j] && x[j] <= 1e-14 * largest) {
                    passive[j] = false;
                    x[j] = 0;
                }
            for (int j = 0; j < n; ++j) z[j] = x[j];
        }
        for (int j = 0; j < n; ++j) x[j] = z[j] > 0 ? z[j] : 0.0;
    }
    return smallObjective(n, G, b, x);
}

void smallHermitianSolve(int n, const std::complex<double>* N, const std::complex<double>* r, std::complex<double>* s) {
    using cd = std::complex<double>;
    checkSize(n, "smallHermitianSolve");
    double scale = 0;
    for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(N[i * n + i].real()));
    if (scale > 0 && std::isfinite(scale)) {
        cd L[kMaxSmallSolve * kMaxSmallSolve];
        for (double ridge : {0.0, 1e-12, 1e-9, 1e-6}) {
            bool ok = true;
            for (int j = 0; j < n && ok; ++j) {
                double d = N[j * n + j].real() + ridge * scale;
                for (int k = 0; k < j; ++k) d -= std::norm(L[j * n + k]);
                if (!(d > 1e-13 * scale)) {
                    ok = false;
                    break;
                }
                const double pivot = std::sqrt(d);
                L[j * n + j] = pivot;
                for (int i = j + 1; i < n; ++i) {
                    cd v = N[i * n + j];
                    for (int k = 0; k < j; ++k) v -= L[i * n + k] * std::conj(L[j * n + k]);
                    L[i * n + j] = v / pivot;
                }
            }
            if (!ok) continue;
            cd y[kMaxSmallSolve];
            for (int i = 0; i < n; ++i) {
                cd v = r[i];
                for (int k = 0; k < i; ++k) v -= L[i * n + k] * y[k];
                y[i] = v / L[i * n + i].real();
            }
            for (int i = n - 1; i >= 0; --i) {
                cd v = y[i];
                for (int k = i + 1; k < n; ++k) v -= std::conj(L[k * n + i]) * s[k];
                s[i] = v / L[i * n + i].real();
            }
            return;
        }
    }
    for (int i = 0; i < n; ++i) s[i] = 0;
}

}  // namespace anechoic
