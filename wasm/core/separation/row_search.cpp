// The row search's continuous part: exact weights at given delays (least squares or NNLS) and
// the Gauss-Newton refinement of the delays.
#include "detail/row_search.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace anechoic::detail {

namespace {
constexpr double kNegligibleGain = 1e-13;  // relative cost decrease below which a row's refinement stops
}  // namespace

RowSearch::RowSearch(const Problem& p, const std::vector<cd>& S, const std::vector<double>& lag, int peaks)
    : p_(p),
      S_(S.data()),
      peaks_(std::min(peaks, kMaxSmallSolve - 1)),
      n_(p.sources),
      K_(p.bins),
      G_(static_cast<int>(p.grid.size())),
      delayed_(static_cast<std::size_t>(n_ * K_)),
      trialDelayed_(delayed_.size()),
      residual_(K_),
      correlation_(static_cast<std::size_t>(n_ * G_)),
      score_(static_cast<std::size_t>(G_)),
      peakScore_(score_.size()),
      product_(delayed_.size()) {
    if (lag.empty()) return;
    const int P = p.period, span = 2 * G_ - 1;
    gridLag_.resize(static_cast<std::size_t>(n_ * n_ * span));
    for (int jl = 0; jl < n_ * n_; ++jl)
        for (int e = 0; e < span; ++e) gridLag_[jl * span + e] = lag[jl * P + wrapIndex(e - (G_ - 1), P)];
}

double RowSearch::costAt(int i, const double* tau, const double* a) {
    delaySources(p_, S_, tau, n_, delayed_.data());
    return residualCost(i, a, delayed_.data());
}

double RowSearch::solve(int i, const double* tau, double* a) { return solveAt(i, tau, a, delayed_.data()); }

double RowSearch::solveAt(int i, const double* tau, double* a, cd* delayed) {
    delaySources(p_, S_, tau, n_, delayed);
    const cd* x = p_.row(i);
    double G[kMaxSources * kMaxSources], b[kMaxSources];
    for (int j = 0; j < n_; ++j) {
        const cd* dj = delayed + j * K_;
        for (int l = 0; l <= j; ++l) {
            const cd* dl = delayed + l * K_;
            double g = 0;
            for (int k = 0; k < K_; ++k) g += dj[k].real() * dl[k].real() + dj[k].imag() * dl[k].imag();
            G[j * n_ + l] = G[l * n_ + j] = g;
        }
        double c = 0;
        for (int k = 0; k < K_; ++k) c += dj[k].real() * x[k].real() + dj[k].imag() * x[k].imag();
        b[j] = c;
    }
    solveWeights(p_, n_, G, b, a);
    return residualCost(i, a, delayed);
}

double RowSearch::refine(int i, double* tau, double* a, double cost, int maxSteps, bool fresh) {
    const int n = n_, K = K_;
    double lambda = 1e-3;
    double trialTau[kMaxSources], trialA[kMaxSources];
    if (!fresh) {
        delaySources(p_, S_, tau, n, delayed_.data());
        residualCost(i, a, delayed_.data());
    }
    for (int step = 0; step < maxSteps; ++step) {
        // residual_ and delayed_ are for (tau, a): computed above, or by the solveAt of the
        // step accepted last (every later solveAt ends the loop).
        int active[kMaxSources];
        int m = 0;
        for (int j = 0; j < n; ++j)
            if (a[j] != 0) active[m++] = j;
        if (m == 0) break;
        const int u2 = 2 * m;
        double H[kMaxSmallSolve * kMaxSmallSolve], g[kMaxSmallSolve];
        for (int u = 0; u < m; ++u) {
            const cd* du = &delayed_[active[u] * K];
            double q0 = 0, q1 = 0;  // Re sum conj(d_u) r, Im sum w conj(d_u) r
            for (int k = 0; k < K; ++k) {
                const cd z = mulConj(du[k], residual_[k]);
                q0 += z.real();
                q1 += p_.omega[k] * z.imag();
            }
            g[u] = -q0;
            g[m + u] = a[active[u]] * q1;
            for (int v = 0; v <= u; ++v) {
                const cd* dv = &delayed_[active[v] * K];
                double p0 = 0, p1 = 0, p2 = 0;
                for (int k = 0; k < K; ++k) {
                    const cd z = mulConj(du[k], dv[k]);
                    p0 += z.real();
                    p1 += p_.omega[k] * z.imag();
                    p2 += p_.omega[k] * p_.omega[k] * z.real();
                }
                const double au = a[active[u]], av = a[active[v]];
                H[u * u2 + v] = H[v * u2 + u] = p0;
                H[(m + u) * u2 + m + v] = H[(m + v) * u2 + m + u] = au * av * p2;
                H[u * u2 + m + v] = H[(m + v) * u2 + u] = av * p1;   // d weight_u, d delay_v
                H[v * u2 + m + u] = H[(m + u) * u2 + v] = -au * p1;  // d weight_v, d delay_u
            }
        }
        bool accepted = false, negligible = false;
        double largestStep = 0;
        for (int attempt = 0; attempt < 4 && !accepted; ++attempt) {
            double damped[kMaxSmallSolve * kMaxSmallSolve], delta[kMaxSmallSolve], rhs[kMaxSmallSolve];
            for (int e = 0; e < u2 * u2; ++e) damped[e] = H[e];
            for (int u = 0; u < u2; ++u) {
                damped[u * u2 + u] += lambda * H[u * u2 + u];
                rhs[u] = -g[u];
            }
            smallLeastSquares(u2, damped, rhs, delta);
            if (attempt == 0) {
                // The quadratic model's gain, -(2 g.delta + delta' H delta): when even that is
                // negligible the row sits at its optimum, and trying the step (and its damped
                // retries) would only spend exact cost evaluations to learn so.
                double predicted = 0;
                for (int u = 0; u < u2; ++u) {
                    double hd = 0;
                    for (int v = 0; v < u2; ++v) hd += H[u * u2 + v] * delta[v];
                    predicted -= delta[u] * (2.0 * g[u] + hd);
                }
                if (!(predicted > kNegligibleGain * cost)) {
                    negligible = true;
                    break;
                }
            }
            for (int j = 0; j < n; ++j) trialTau[j] = tau[j];
            largestStep = 0;
            for (int u = 0; u < m; ++u) {
                const double change = std::max(-2.0, std::min(2.0, delta[m + u]));  // stay in the basin
                trialTau[active[u]] = clampDelay(p_, tau[active[u]] + change);
                largestStep = std::max(largestStep, std::abs(change));
            }
            const double trialCost = solveAt(i, trialTau, trialA, trialDelayed_.data());
            if (trialCost < cost) {
                accepted = true;
                negligible = cost - trialCost <= kNegligibleGain * cost;
                cost = trialCost;
                for (int j = 0; j < n; ++j) {
                    a[j] = trialA[j];
                    tau[j] = trialTau[j];
                }
                std::swap(delayed_, trialDelayed_);
                lambda = std::max(lambda * 0.1, 1e-9);
            } else {
                lambda *= 10;
            }
        }
        if (!accepted || negligible || largestStep < 1e-10) break;
    }
    return cost;
}

double RowSearch::residualCost(int i, const double* a, const cd* delayed) {
    const cd* x = p_.row(i);
    double inBand = 0, explained = 0;
    for (int k = 0; k < K_; ++k) {
        cd r = x[k];
        for (int j = 0; j < n_; ++j) r -= cd(a[j] * delayed[j * K_ + k].real(), a[j] * delayed[j * K_ + k].imag());
        residual_[k] = r;
        inBand += std::norm(r);
        explained += std::norm(x[k]);
    }
    // ||x||^2 - ||x_band||^2 is the part outside the model; adding the in-band residual
    // this way keeps the exact-fit cost at rounding level.
    return std::max(0.0, p_.energy[i] - explained) + inBand;
}

int RowSearch::toGridIndex(double tau) const {
    long long d = std::llround(tau);
    if (p_.bounded)
        d = std::max<long long>(p_.grid.front(), std::min<long long>(p_.grid.back(), d));
    else
        d = static_cast<long long>(wrapDelay(static_cast<double>(d), p_.period));
    if (d < p_.grid.front()) d += p_.period;
    if (d > p_.grid.back()) d -= p_.period;
    return static_cast<int>(d - p_.grid.front());
}

}  // namespace anechoic::detail
