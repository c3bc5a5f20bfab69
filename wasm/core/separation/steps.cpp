// Step II: the row updates (b), the source update (a), the row costs and the normalisation.
#include "detail/steps.hpp"

#include "detail/row_search.hpp"
#include "parallel_for.hpp"

#include <algorithm>
#include <cmath>

namespace anechoic::detail {

namespace {

constexpr int kRowChunk = 64;              // rows per partial sum in step (a): fixed, so sums do not depend on threads
constexpr double kExhaustiveBudget = 2e6;  // placements x n^2 one row's exhaustive search may try (~10 ms)

// Lag tables of the current sources, shared read-only by all rows in step (b):
// lag[(j n + l) P + d] = <s_j(. - tau_j), s_l(. - tau_l)> for tau_j - tau_l = d (mod P).
std::vector<double> makeLagTable(const Problem& p, const std::vector<cd>& S) {
    const int n = p.sources, K = p.bins, P = p.period;
    std::vector<double> lag(static_cast<std::size_t>(n * n * P), 0.0);
    for (int j = 0; j < n; ++j)
        for (int l = 0; l < n; ++l)
            for (int d = 0; d < P; ++d) {
                double sum = 0;
                for (int k = 0; k < K; ++k) {
                    const cd z = mulConj(S[j * K + k], S[l * K + k]);
                    sum += z.real() * p.cycleCos[k * P + d] - z.imag() * p.cycleSin[k * P + d];
                }
                lag[(j * n + l) * P + d] = sum;
            }
    return lag;
}

}  // namespace

ExhaustivePlan exhaustivePlan(const Problem& p) {
    if (p.positive) return {};
    const double G = static_cast<double>(p.grid.size()), n = p.sources;
    const double all = std::pow(G, n) * n * n, pairs = 0.5 * n * (n - 1) * G * G * n * n;
    if (all <= kExhaustiveBudget) return {ExhaustiveMode::AllPlacements, all};
    if (pairs <= kExhaustiveBudget) return {ExhaustiveMode::PairPlacements, pairs};
    return {};
}

double updateRows(const Problem& p, State& state, const std::vector<char>& search, int peaks) {
    const int n = p.sources;
    const std::vector<double> lag = makeLagTable(p, state.S);
    std::vector<double> change(static_cast<std::size_t>(p.rows), 0.0);
    std::vector<double> tauRows(static_cast<std::size_t>(p.rows * n)), aRows(tauRows.size());
    Eigen::VectorXd cost = state.rowCost;
    parallelFor(p.rows, p.threads, [&](int begin, int end, int) {
        RowSearch rows(p, state.S, lag, peaks);
        double tau[kMaxSources], a[kMaxSources], t0[kMaxSources];
        for (int i = begin; i < end; ++i) {
            for (int j = 0; j < n; ++j) t0[j] = tau[j] = state.T(i, j);
            double c = rows.solve(i, tau, a);
            c = rows.refine(i, tau, a, c, 2, true);
            if (search[i]) c = rows.search(i, tau, a, c, search[i] == kExhaustiveSearch);
            if (c < state.rowCost(i)) {
                cost(i) = c;
                for (int j = 0; j < n; ++j) {
                    change[i] = std::max(change[i], std::abs(wrapDelay(tau[j] - t0[j], p.period)));
                    tauRows[i * n + j] = tau[j];
                    aRows[i * n + j] = a[j];
                }
            } else {
                for (int j = 0; j < n; ++j) {
                    tauRows[i * n + j] = state.T(i, j);
                    aRows[i * n + j] = state.A(i, j);
                }
            }
        }
    });
    for (int i = 0; i < p.rows; ++i)
        for (int j = 0; j < n; ++j) {
            state.T(i, j) = tauRows[i * n + j];
            state.A(i, j) = aRows[i * n + j];
        }
    state.rowCost = cost;
    return *std::max_element(change.begin(), change.end());
}

void updateSources(const Problem& p, State& state) {
    const int n = p.sources, K = p.bins;
    const int chunks = (p.rows + kRowChunk - 1) / kRowChunk;
    const std::size_t perChunk = static_cast<std::size_t>(K * (n * n + n));
    std::vector<cd> partial(perChunk * static_cast<std::size_t>(chunks), cd(0, 0));
    parallelFor(chunks, p.threads, [&](int begin, int end, int) {
        for (int c = begin; c < end; ++c) {
            cd* normal = &partial[perChunk * c];
            cd* rhs = normal + K * n * n;
            const int first = c * kRowChunk, last = std::min(p.rows, first + kRowChunk);
            for (int i = first; i < last; ++i) {
                cd step[kMaxSources], B[kMaxSources];
                for (int j = 0; j < n; ++j) {
                    step[j] = delayPhasor(p, state.T(i, j));
                    B[j] = state.A(i, j) * step[j];
                }
                const cd* x = p.row(i);
                for (int k = 0; k < K; ++k) {
                    cd* N = normal + k * n * n;
                    for (int j = 0; j < n; ++j) {
                        for (int l = 0; l < n; ++l) N[j * n + l] += mulConj(B[j], B[l]);
                        rhs[k * n + j] += mulConj(B[j], x[k]);
                    }
                    for (int j = 0; j < n; ++j) B[j] = mul(B[j], step[j]);
                }
            }
        }
    });
    for (int c = 1; c < chunks; ++c)
        for (std::size_t e = 0; e < perChunk; ++e) partial[e] += partial[perChunk * c + e];
    const cd* normal = partial.data();
    const cd* rhs = normal + K * n * n;
    cd s[kMaxSources];
    for (int k = 0; k < K; ++k) {
        smallHermitianSolve(n, normal + k * n * n, rhs + k * n, s);
        for (int j = 0; j < n; ++j) state.S[j * K + k] = s[j];
    }
}

void computeCosts(const Problem& p, State& state) {
    state.rowCost.resize(p.rows);
    const std::vector<double> noLags;
    parallelFor(p.rows, p.threads, [&](int begin, int end, int) {
        RowSearch rows(p, state.S, noLags, p.candidates);
        double tau[kMaxSources], a[kMaxSources];
        for (int i = begin; i < end; ++i) {
            for (int j = 0; j < p.sources; ++j) {
                tau[j] = state.T(i, j);
                a[j] = state.A(i, j);
            }
            state.rowCost(i) = rows.costAt(i, tau, a);
        }
    });
}

void normalise(const Problem& p, State& state) {
    const int P = p.period, K = p.bins;
    std::vector<double> values;
    for (int j = 0; j < p.sources; ++j) {
        values.clear();
        for (int i = 0; i < p.rows; ++i)
            if (state.A(i, j) != 0) {
                double v = std::fmod(state.T(i, j), static_cast<double>(P));
                if (v < 0) v += P;
                values.push_back(v);
            }
        double centre = 0;
        if (!values.empty()) {
            std::sort(values.begin(), values.end());
            const std::size_t m = values.size();
            std::size_t gapAt = m - 1;
            double gap = values[0] + P - values[m - 1];
            for (std::size_t t = 0; t + 1 < m; ++t)
                if (values[t + 1] - values[t] > gap) {
                    gap = values[t + 1] - values[t];
                    gapAt = t;
                }
            const double start = values[(gapAt + 1) % m];
            centre = wrapDelay(start + (P - gap) / 2, P);
        }
        if (centre != 0) {
            const cd step = unitPhasor(-p.omega[0] * centre);
            cd phasor = step;
            for (int k = 0; k < K; ++k) {
                state.S[j * K + k] *= phasor;
                phasor *= step;
            }
            for (int i = 0; i < p.rows; ++i) state.T(i, j) = clampDelay(p, wrapDelay(state.T(i, j) - centre, P));
        }
        double power = 0;
        for (int k = 0; k < K; ++k) power += std::norm(state.S[j * K + k]);
        const double rms = std::sqrt(power / P);
        if (rms > 0) {
            for (int k = 0; k < K; ++k) state.S[j * K + k] /= rms;
            for (int i = 0; i < p.rows; ++i) state.A(i, j) *= rms;
        }
        double sum = 0;
        for (int i = 0; i < p.rows; ++i) sum += state.A(i, j);
        if (!p.positive && sum < 0) {
            for (int k = 0; k < K; ++k) state.S[j * K + k] = -state.S[j * K + k];
            for (int i = 0; i < p.rows; ++i) state.A(i, j) = -state.A(i, j);
        }
    }
}

}  // namespace anechoic::detail
