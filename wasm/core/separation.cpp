#include "separation.hpp"

#include "fourier.hpp"
#include "nmf.hpp"
#include "nnls.hpp"
#include "parallel_for.hpp"
#include "seeded_random.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace anechoic {

namespace {

using cd = std::complex<double>;
using RowMajorComplex = Eigen::Matrix<cd, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxSources = kMaxSmallSize / 2;  // the Gauss-Newton system has 2 unknowns per source
constexpr int kSourceChunk = 64;  // rows per partial sum in step (a): fixed, so sums do not depend on threads

double wrapDelay(double tau, int period) {
    const double p = period;
    double w = std::fmod(tau, p);
    if (w > p / 2) w -= p;
    if (w <= -p / 2) w += p;
    return w;
}

int wrapIndex(long long d, int period) {
    const long long r = d % period;
    return static_cast<int>(r < 0 ? r + period : r);
}

// Everything about the data that the iterations read. Spectra are scaled by sqrt(2/P) so that
// a plain sum over bins 1..K is the time-domain inner product (every such bin stands for itself
// and its mirror; DC and Nyquist, counted once, are outside the model and sit in outOfBand).
struct Problem {
    int rows = 0, period = 0, bins = 0, sources = 0;
    bool positive = false;
    bool bounded = false;
    double bound = 0;
    int threads = 1;
    int candidates = 3;
    RowMajorComplex spectra;    // rows x bins: bin k at column k - 1
    Eigen::VectorXd energy;     // ||x_i||^2 over the period
    Eigen::VectorXd outOfBand;  // the part of ||x_i||^2 no band-limited model can explain
    double totalVariance = 0;
    std::vector<double> omega;  // 2 pi k / P, k = 1..K
    std::vector<int> grid;      // the integer delays the coarse search may visit
    std::unique_ptr<FourierPlan> plan;
};

struct State {
    RowMajorComplex S;  // sources x bins, scaled like the spectra
    Eigen::MatrixXd A, T;
    Eigen::VectorXd rowCost;
    double cost() const {
        double sum = 0;
        for (Eigen::Index i = 0; i < rowCost.size(); ++i) sum += rowCost(i);
        return sum;
    }
};

struct Workspace {
    std::vector<cd> delayed, residual, low;
    Spectrum scratch;
    std::vector<double> correlation, signal;
    explicit Workspace(const Problem& p)
        : delayed(static_cast<std::size_t>(p.sources * p.bins)),
          residual(static_cast<std::size_t>(p.bins)),
          low(static_cast<std::size_t>(p.bins + 1)),
          correlation(static_cast<std::size_t>(p.sources * p.period)),
          signal(static_cast<std::size_t>(p.period)) {}
};

// Lag tables of the current sources, shared read-only by all rows in step (b):
// lagGram[(j n + l) P + d] = <s_j(. - tau_j), s_l(. - tau_l)> for tau_j - tau_l = d.
struct SourceTables {
    std::vector<double> lagGram;
};

Problem makeProblem(const Eigen::MatrixXd& centred, int bandLimit, const SeparationOptions& options) {
    Problem p;
    p.rows = static_cast<int>(centred.rows());
    p.period = static_cast<int>(centred.cols());
    p.bins = bandLimit;
    p.sources = options.sources;
    p.positive = options.positive;
    p.bounded = options.maxDelay >= 0 && options.maxDelay < p.period / 2.0;
    p.bound = p.bounded ? options.maxDelay : p.period / 2.0;
    p.threads = std::max(1, options.threads);
    p.candidates = std::max(1, options.delayCandidates);
    p.plan = std::make_unique<FourierPlan>(static_cast<std::size_t>(p.period));
    p.spectra.resize(p.rows, p.bins);
    p.energy.resize(p.rows);
    p.outOfBand.resize(p.rows);
    const double scale = std::sqrt(2.0 / p.period);
    Spectrum half(static_cast<std::size_t>(p.period / 2 + 1)), scratch;
    std::vector<double> row(static_cast<std::size_t>(p.period));
    for (int i = 0; i < p.rows; ++i) {
        for (int t = 0; t < p.period; ++t) row[t] = centred(i, t);
        p.plan->forward(row.data(), half.data(), scratch);
        double outside = 0;
        for (int k = 0; k <= p.period / 2; ++k) {
            const double weight = (k == 0 || 2 * k == p.period) ? 1.0 : 2.0;  // half-spectrum weights
            if (k >= 1 && k <= p.bins)
                p.spectra(i, k - 1) = scale * half[k];
            else
                outside += weight * std::norm(half[k]) / p.period;
        }
        p.outOfBand(i) = outside;
        p.energy(i) = centred.row(i).squaredNorm();
    }
    p.totalVariance = p.energy.sum();
    p.omega.resize(static_cast<std::size_t>(p.bins));
    for (int k = 1; k <= p.bins; ++k) p.omega[k - 1] = 2.0 * kPi * k / p.period;
    const int reach = static_cast<int>(std::floor(p.bound));
    if (p.bounded) {
        for (int d = -reach; d <= reach; ++d) p.grid.push_back(d);
    } else {
        for (int d = -((p.period - 1) / 2); d <= p.period / 2; ++d) p.grid.push_back(d);
    }
    return p;
}

// out[j K + k] = e^{-i w_k tau_j} S_jk: the spectrum of s_j(t - tau_j).
void delaySources(const Problem& p, const cd* S, const double* tau, int count, cd* out) {
    for (int j = 0; j < count; ++j) {
        const cd step = std::polar(1.0, -p.omega[0] * tau[j]);
        cd phasor = step;
        for (int k = 0; k < p.bins; ++k) {
            out[j * p.bins + k] = phasor * S[j * p.bins + k];
            // Re-anchor every 16 bins so rounding in the recurrence cannot accumulate.
            if ((k & 15) == 15)
                phasor = std::polar(1.0, -p.omega[k + 1 < p.bins ? k + 1 : k] * tau[j]);
            else
                phasor *= step;
        }
    }
}

double clampDelay(const Problem& p, double tau) {
    if (p.bounded) return std::min(p.bound, std::max(-p.bound, tau));
    return wrapDelay(tau, p.period);
}

SmallVector solveWeights(const Problem& p, const SmallMatrix& G, const SmallVector& b) {
    return p.positive ? nonNegativeLeastSquaresGram(G, b) : leastSquaresGram(G, b);
}

// Exact cost of row i for the weights a and the delayed sources in ws.delayed.
double residualCost(const Problem& p, int i, const SmallVector& a, Workspace& ws) {
    const int n = p.sources, K = p.bins;
    const cd* x = p.spectra.data() + static_cast<std::ptrdiff_t>(i) * K;
    double sum = 0;
    for (int k = 0; k < K; ++k) {
        cd r = x[k];
        for (int j = 0; j < n; ++j) r -= a(j) * ws.delayed[j * K + k];
        ws.residual[k] = r;
        sum += std::norm(r);
    }
    return sum + p.outOfBand(i);
}

// Optimal weights of row i at the delays tau; returns the exact cost.
double solveRow(const Problem& p, const cd* S, int i, const double* tau, SmallVector& a, Workspace& ws) {
    const int n = p.sources, K = p.bins;
    delaySources(p, S, tau, n, ws.delayed.data());
    const cd* x = p.spectra.data() + static_cast<std::ptrdiff_t>(i) * K;
    SmallMatrix G(n, n);
    SmallVector b(n);
    for (int j = 0; j < n; ++j) {
        const cd* dj = &ws.delayed[j * K];
        for (int l = 0; l <= j; ++l) {
            const cd* dl = &ws.delayed[l * K];
            double g = 0;
            for (int k = 0; k < K; ++k) g += dj[k].real() * dl[k].real() + dj[k].imag() * dl[k].imag();
            G(j, l) = G(l, j) = g;
        }
        double c = 0;
        for (int k = 0; k < K; ++k) c += dj[k].real() * x[k].real() + dj[k].imag() * x[k].imag();
        b(j) = c;
    }
    a = solveWeights(p, G, b);
    return residualCost(p, i, a, ws);
}

// Gauss-Newton (Levenberg-damped) on the continuous delays of row i, the weights re-solved
// exactly after every step (variable projection); a step is taken only if it lowers the cost.
double refineRow(const Problem& p, const cd* S, int i, double* tau, SmallVector& a, double cost, Workspace& ws,
                 int maxSteps) {
    const int n = p.sources, K = p.bins;
    double lambda = 1e-4;
    double trialTau[kMaxSources];
    SmallVector trialA;
    for (int step = 0; step < maxSteps; ++step) {
        residualCost(p, i, a, ws);  // refreshes ws.residual for (tau, a); ws.delayed is current
        int active[kMaxSources];
        int m = 0;
        for (int j = 0; j < n; ++j)
            if (a(j) != 0) active[m++] = j;
        if (m == 0) break;
        // Unknowns: weights of the active sources, then their delays.
        SmallMatrix H = SmallMatrix::Zero(2 * m, 2 * m);
        SmallVector g = SmallVector::Zero(2 * m);
        for (int u = 0; u < m; ++u) {
            const cd* du = &ws.delayed[active[u] * K];
            cd q0 = 0, q1 = 0;
            for (int k = 0; k < K; ++k) {
                const cd z = std::conj(du[k]) * ws.residual[k];
                q0 += z;
                q1 += p.omega[k] * z;
            }
            g(u) = -q0.real();
            g(m + u) = a(active[u]) * q1.imag();
            for (int v = 0; v <= u; ++v) {
                const cd* dv = &ws.delayed[active[v] * K];
                cd p0 = 0, p1 = 0, p2 = 0, p1t = 0;
                for (int k = 0; k < K; ++k) {
                    const cd z = std::conj(du[k]) * dv[k];
                    p0 += z;
                    p1 += p.omega[k] * z;
                    p2 += p.omega[k] * p.omega[k] * z;
                }
                p1t = std::conj(p1);  // sum w conj(d_v) d_u
                const double au = a(active[u]), av = a(active[v]);
                H(u, v) = H(v, u) = p0.real();
                H(m + u, m + v) = H(m + v, m + u) = au * av * p2.real();
                H(u, m + v) = H(m + v, u) = av * p1.imag();   // d weight_u, d delay_v
                H(v, m + u) = H(m + u, v) = au * p1t.imag();  // d weight_v, d delay_u
            }
        }
        bool accepted = false;
        double largestStep = 0;
        for (int attempt = 0; attempt < 6 && !accepted; ++attempt) {
            SmallMatrix damped = H;
            const double floor = 1e-12 * std::max(H.diagonal().maxCoeff(), 1e-300);
            for (int u = 0; u < 2 * m; ++u) damped(u, u) += lambda * H(u, u) + floor;
            const SmallVector delta = -leastSquaresGram(damped, g);
            for (int j = 0; j < n; ++j) trialTau[j] = tau[j];
            largestStep = 0;
            for (int u = 0; u < m; ++u) {
                const double change = std::max(-2.0, std::min(2.0, delta(m + u)));  // stay in the basin
                trialTau[active[u]] = clampDelay(p, tau[active[u]] + change);
                largestStep = std::max(largestStep, std::abs(change));
            }
            const double trialCost = solveRow(p, S, i, trialTau, trialA, ws);
            if (trialCost < cost) {
                accepted = true;
                cost = trialCost;
                a = trialA;
                for (int j = 0; j < n; ++j) tau[j] = trialTau[j];
                lambda = std::max(lambda * 0.1, 1e-12);
            } else {
                lambda *= 10;
            }
        }
        if (!accepted) {
            delaySources(p, S, tau, n, ws.delayed.data());  // leave ws consistent with (tau, a)
            break;
        }
        if (largestStep < 1e-11) break;
    }
    return cost;
}

SourceTables makeTables(const Problem& p, const RowMajorComplex& S) {
    const int n = p.sources, K = p.bins, P = p.period;
    SourceTables tables;
    tables.lagGram.assign(static_cast<std::size_t>(n * n * P), 0.0);
    Spectrum scratch;
    std::vector<cd> low(static_cast<std::size_t>(K + 1));
    std::vector<double> lag(static_cast<std::size_t>(P));
    for (int j = 0; j < n; ++j)
        for (int l = 0; l < n; ++l) {
            low[0] = 0;
            for (int k = 0; k < K; ++k) low[k + 1] = std::conj(S(j, k)) * S(l, k);
            p.plan->inverseLowBins(low.data(), low.size(), lag.data(), scratch);
            // inverseLowBins gives (1/P)(2 Re sum ...); the table holds Re sum ...
            for (int d = 0; d < P; ++d) tables.lagGram[(j * n + l) * P + d] = 0.5 * P * lag[d];
        }
    return tables;
}

// Step (b) for one row: global integer search, then continuous refinement. Writes the new
// weights/delays/cost (never worse than the old ones) and returns the largest delay change.
// Quick mode (every row, every iteration): coordinate and shift moves from the current delays and
// refinement. Thorough mode (rows that look stuck, see updateRows): beam search, pair moves and
// several refined candidates as well.
double searchRow(const Problem& p, const State& state, const SourceTables& tables, int i, bool thorough,
                 double* tauOut, double* aOut, double& costOut, Workspace& ws) {
    const int n = p.sources, K = p.bins, P = p.period;
    const cd* S = state.S.data();
    const cd* x = p.spectra.data() + static_cast<std::ptrdiff_t>(i) * K;
    // Cross-correlations c_j(d) = <s_j(. - d), x_i> for every integer d, by one inverse FFT each.
    for (int j = 0; j < n; ++j) {
        ws.low[0] = 0;
        for (int k = 0; k < K; ++k) ws.low[k + 1] = std::conj(S[j * K + k]) * x[k];
        p.plan->inverseLowBins(ws.low.data(), ws.low.size(), ws.signal.data(), ws.scratch);
        for (int d = 0; d < P; ++d) ws.correlation[j * P + d] = 0.5 * P * ws.signal[d];
    }
    auto lag = [&](int j, int l, long long d) { return tables.lagGram[(j * n + l) * P + wrapIndex(d, P)]; };
    auto corr = [&](int j, long long d) { return ws.correlation[j * P + wrapIndex(d, P)]; };
    // Profile cost of the sources marked in `use` at integer delays, the others' weights zero.
    auto subsetCost = [&](const int* d, const bool* use, SmallVector& a) {
        int index[kMaxSources];
        int m = 0;
        for (int j = 0; j < n; ++j)
            if (use[j]) index[m++] = j;
        SmallMatrix G(m, m);
        SmallVector b(m);
        for (int u = 0; u < m; ++u) {
            b(u) = corr(index[u], d[index[u]]);
            for (int v = 0; v < m; ++v)
                G(u, v) = lag(index[u], index[v], static_cast<long long>(d[index[u]]) - d[index[v]]);
        }
        const SmallVector sub = solveWeights(p, G, b);
        a = SmallVector::Zero(n);
        for (int u = 0; u < m; ++u) a(index[u]) = sub(u);
        return p.energy(i) + gramObjective(G, b, sub);
    };
    // Correlation of source j with the residual of the other sources' fixed weights, as a
    // score for placing j at each integer delay (the exact gain when only a_j is refitted).
    auto placementScores = [&](int j, const int* d, const bool* use, const SmallVector& a, std::vector<double>& score) {
        score.resize(p.grid.size());
        for (std::size_t g = 0; g < p.grid.size(); ++g) {
            const int e = p.grid[g];
            double rho = corr(j, e);
            for (int l = 0; l < n; ++l)
                if (use[l] && l != j && a(l) != 0) rho -= a(l) * lag(j, l, static_cast<long long>(e) - d[l]);
            score[g] = p.positive ? (rho > 0 ? rho * rho : 0.0) : rho * rho;
        }
    };
    // The `count` highest local maxima of a score over the grid (circular unless bounded).
    auto topPeaks = [&](const std::vector<double>& score, int count, int* out) {
        const int G = static_cast<int>(score.size());
        int found = 0;
        std::pair<double, int> top[kMaxSmallSize];
        for (int g = 0; g < G; ++g) {
            const double s = score[g];
            const double left = g > 0 ? score[g - 1] : (p.bounded ? -1.0 : score[G - 1]);
            const double right = g + 1 < G ? score[g + 1] : (p.bounded ? -1.0 : score[0]);
            if (!(s >= left && s > right) || s <= 0) continue;
            if (found < count) {
                top[found++] = {s, p.grid[g]};
            } else if (s > top[found - 1].first) {
                top[found - 1] = {s, p.grid[g]};
            } else {
                continue;
            }
            for (int q = found - 1; q > 0 && top[q].first > top[q - 1].first; --q) std::swap(top[q], top[q - 1]);
        }
        for (int q = 0; q < found; ++q) out[q] = top[q].second;
        return found;
    };

    int current[kMaxSources];
    bool all[kMaxSources];
    for (int j = 0; j < n; ++j) {
        const double t = state.T(i, j);
        current[j] = static_cast<int>(std::lround(t));
        if (p.bounded) current[j] = std::max(p.grid.front(), std::min(p.grid.back(), current[j]));
        else current[j] = static_cast<int>(wrapDelay(current[j], P));
        all[j] = true;
    }

    // Beam search over integer delays (matching pursuit with backtracking): sources are placed
    // one at a time; every partial placement is extended by the strongest peaks of each free
    // source's residual correlation, the extensions are scored with all weights refitted, and the
    // best few survive. A half-cycle shift with a sign flip, or two sources swapping roles, stays
    // in the beam instead of being decided greedily.
    struct Partial {
        int delay[kMaxSources];
        bool use[kMaxSources];
        SmallVector a;
        double cost;
    };
    const int peaks = std::min(p.candidates, kMaxSmallSize);
    const std::size_t beamWidth = static_cast<std::size_t>(4 * peaks);
    std::vector<Partial> beam(1), next;
    for (int j = 0; j < n; ++j) {
        beam[0].delay[j] = 0;
        beam[0].use[j] = false;
    }
    beam[0].a = SmallVector::Zero(n);
    beam[0].cost = p.energy(i);
    std::vector<double> score;
    int top[kMaxSmallSize];
    for (int level = 0; thorough && level < n; ++level) {
        next.clear();
        for (const Partial& partial : beam)
            for (int j = 0; j < n; ++j) {
                if (partial.use[j]) continue;
                placementScores(j, partial.delay, partial.use, partial.a, score);
                const int count = topPeaks(score, peaks, top);
                for (int c = 0; c < count; ++c) {
                    Partial child = partial;
                    child.delay[j] = top[c];
                    child.use[j] = true;
                    child.cost = subsetCost(child.delay, child.use, child.a);
                    next.push_back(child);
                }
            }
        if (next.empty()) break;
        std::stable_sort(next.begin(), next.end(), [](const Partial& x, const Partial& y) { return x.cost < y.cost; });
        beam.clear();
        for (const Partial& candidate : next) {
            bool duplicate = false;
            for (const Partial& kept : beam) {
                bool same = true;
                for (int j = 0; j < n && same; ++j)
                    same = kept.use[j] == candidate.use[j] && (!kept.use[j] || kept.delay[j] == candidate.delay[j]);
                if (same) {
                    duplicate = true;
                    break;
                }
            }
            if (!duplicate) beam.push_back(candidate);
            if (beam.size() == beamWidth) break;
        }
    }

    // Coordinate moves: each delay in turn over the whole grid, scored with the other weights
    // fixed, the winner checked with all weights refitted; then the whole row shifted.
    std::vector<double> rowJ, rowL;
    auto polish = [&](int* d, SmallVector& a, double& cost, bool pairMoves) {
        int trial[kMaxSources];
        SmallVector trialA;
        auto consider = [&]() {
            const double c = subsetCost(trial, all, trialA);
            if (c < cost) {
                cost = c;
                a = trialA;
                for (int j = 0; j < n; ++j) d[j] = trial[j];
                return true;
            }
            return false;
        };
        for (int sweep = 0; sweep < 3; ++sweep) {
            bool moved = false;
            for (int j = 0; j < n; ++j) {
                placementScores(j, d, all, a, score);
                const int g = static_cast<int>(std::max_element(score.begin(), score.end()) - score.begin());
                if (p.grid[g] == d[j] || score[g] <= 0) continue;
                for (int l = 0; l < n; ++l) trial[l] = d[l];
                trial[j] = p.grid[g];
                moved = consider() || moved;
            }
            // Pair moves: two delays jointly over the whole grid, their two weights refitted in
            // closed form with the others fixed: escapes minima where no single delay can move.
            if (pairMoves)
                for (int j = 0; j < n; ++j)
                    for (int l = j + 1; l < n; ++l) {
                        const double gjj = lag(j, j, 0), gll = lag(l, l, 0);
                        if (gjj <= 0 || gll <= 0) continue;
                        const std::size_t G = p.grid.size();
                        rowJ.resize(G);
                        rowL.resize(G);
                        for (std::size_t g = 0; g < G; ++g) {
                            const int e = p.grid[g];
                            double rj = corr(j, e), rl = corr(l, e);
                            for (int m = 0; m < n; ++m)
                                if (m != j && m != l && a(m) != 0) {
                                    rj -= a(m) * lag(j, m, static_cast<long long>(e) - d[m]);
                                    rl -= a(m) * lag(l, m, static_cast<long long>(e) - d[m]);
                                }
                            rowJ[g] = rj;
                            rowL[g] = rl;
                        }
                        double topGain = -1;
                        int topJ = d[j], topL = d[l];
                        for (std::size_t gj = 0; gj < G; ++gj) {
                            const double rj = rowJ[gj];
                            for (std::size_t gl = 0; gl < G; ++gl) {
                                const double rl = rowL[gl];
                                const double c = lag(j, l, static_cast<long long>(p.grid[gj]) - p.grid[gl]);
                                const double det = gjj * gll - c * c;
                                double gain;
                                const double wj = det > 0 ? (gll * rj - c * rl) / det : -1;
                                const double wl = det > 0 ? (gjj * rl - c * rj) / det : -1;
                                if (det > 1e-12 * gjj * gll && (!p.positive || (wj >= 0 && wl >= 0))) {
                                    gain = wj * rj + wl * rl;
                                } else {
                                    const double sj = p.positive ? std::max(rj, 0.0) : rj;
                                    const double sl = p.positive ? std::max(rl, 0.0) : rl;
                                    gain = std::max(sj * sj / gjj, sl * sl / gll);
                                }
                                if (gain > topGain) {
                                    topGain = gain;
                                    topJ = p.grid[gj];
                                    topL = p.grid[gl];
                                }
                            }
                        }
                        if (topJ == d[j] && topL == d[l]) continue;
                        for (int m = 0; m < n; ++m) trial[m] = d[m];
                        trial[j] = topJ;
                        trial[l] = topL;
                        moved = consider() || moved;
                    }
            if (!p.bounded) {
                double base = 0;
                for (int j = 0; j < n; ++j) base += a(j) * corr(j, d[j]);
                double topGain = 0;
                int topShift = 0;
                for (int shift = 1; shift < P; ++shift) {
                    double gain = -base;
                    for (int j = 0; j < n; ++j) gain += a(j) * corr(j, static_cast<long long>(d[j]) + shift);
                    if (gain > topGain) {
                        topGain = gain;
                        topShift = shift;
                    }
                }
                if (topShift != 0) {
                    for (int j = 0; j < n; ++j) trial[j] = static_cast<int>(wrapDelay(d[j] + topShift, P));
                    moved = consider() || moved;
                }
            }
            if (!moved) break;
        }
    };
    // Polished integer configurations: from the current delays and from the best of the beam.
    struct Coarse {
        int delay[kMaxSources];
        double cost;
    };
    std::vector<Coarse> coarse;
    auto addCoarse = [&](const int* start, bool pairs) {
        Coarse c;
        SmallVector a;
        for (int j = 0; j < n; ++j) c.delay[j] = start[j];
        c.cost = subsetCost(c.delay, all, a);
        polish(c.delay, a, c.cost, pairs);
        for (const Coarse& other : coarse) {
            bool same = true;
            for (int j = 0; j < n && same; ++j) same = wrapIndex(other.delay[j] - c.delay[j], P) == 0;
            if (same) return;
        }
        coarse.push_back(c);
    };
    addCoarse(current, thorough);
    for (std::size_t b = 0; thorough && b < beam.size() && coarse.size() <= beamWidth; ++b) {
        if (beam[b].cost >= p.energy(i)) continue;
        int d[kMaxSources];
        for (int j = 0; j < n; ++j) d[j] = beam[b].use[j] ? beam[b].delay[j] : current[j];
        addCoarse(d, b == 0);
    }
    std::stable_sort(coarse.begin(), coarse.end(), [](const Coarse& x, const Coarse& y) { return x.cost < y.cost; });

    // Continuous refinement of the current delays, and of the best coarse configurations elsewhere:
    // half a sample of misalignment on the grid can hide the true basin, so several are refined.
    double tau[kMaxSources];
    SmallVector a;
    for (int j = 0; j < n; ++j) tau[j] = state.T(i, j);
    double cost = solveRow(p, S, i, tau, a, ws);
    cost = refineRow(p, S, i, tau, a, cost, ws, 3);
    int refined = 0;
    for (const Coarse& c : coarse) {
        if (refined == (thorough ? p.candidates : 1)) break;
        bool elsewhere = false;
        for (int j = 0; j < n; ++j) elsewhere = elsewhere || wrapIndex(c.delay[j] - current[j], P) != 0;
        if (!elsewhere) continue;
        ++refined;
        double tau2[kMaxSources];
        SmallVector a2;
        for (int j = 0; j < n; ++j) tau2[j] = c.delay[j];
        double cost2 = solveRow(p, S, i, tau2, a2, ws);
        cost2 = refineRow(p, S, i, tau2, a2, cost2, ws, 8);
        if (cost2 < cost) {
            cost = cost2;
            a = a2;
            for (int j = 0; j < n; ++j) tau[j] = tau2[j];
        }
    }
    double change = 0;
    if (cost < state.rowCost(i)) {
        for (int j = 0; j < n; ++j) {
            change = std::max(change, std::abs(wrapDelay(tau[j] - state.T(i, j), P)));
            tauOut[j] = tau[j];
            aOut[j] = a(j);
        }
        costOut = cost;
    } else {
        for (int j = 0; j < n; ++j) {
            tauOut[j] = state.T(i, j);
            aOut[j] = state.A(i, j);
        }
        costOut = state.rowCost(i);
    }
    return change;
}

// Rows whose residual stands out (above 3x the median row residual, at most 5% of the rows,
// the worst first) are likely in a wrong delay basin and get the thorough search.
std::vector<char> rowsThatLookStuck(const Problem& p, const State& state) {
    std::vector<char> flag(static_cast<std::size_t>(p.rows), 0);
    std::vector<double> sorted(state.rowCost.data(), state.rowCost.data() + p.rows);
    std::nth_element(sorted.begin(), sorted.begin() + p.rows / 2, sorted.end());
    const double threshold = 3.0 * sorted[p.rows / 2] + 1e-20 * p.totalVariance / p.rows;
    std::vector<std::pair<double, int>> outliers;
    for (int i = 0; i < p.rows; ++i)
        if (state.rowCost(i) > threshold) outliers.emplace_back(-state.rowCost(i), i);
    std::sort(outliers.begin(), outliers.end());
    const std::size_t cap = static_cast<std::size_t>(std::max(1, p.rows / 20));
    for (std::size_t r = 0; r < outliers.size() && r < cap; ++r) flag[outliers[r].second] = 1;
    return flag;
}

// Step (b) over all rows; returns the largest delay change.
double updateRows(const Problem& p, State& state, bool allThorough) {
    const SourceTables tables = makeTables(p, state.S);
    const std::vector<char> thorough =
        allThorough ? std::vector<char>(static_cast<std::size_t>(p.rows), 1) : rowsThatLookStuck(p, state);
    Eigen::MatrixXd A(p.rows, p.sources), T(p.rows, p.sources);
    Eigen::VectorXd cost(p.rows);
    std::vector<double> change(static_cast<std::size_t>(p.rows), 0.0);
    // Row-major scratch rows, so every row writes only its own memory.
    std::vector<double> tauRows(static_cast<std::size_t>(p.rows * p.sources)), aRows(tauRows.size());
    parallelFor(p.rows, p.threads, [&](int begin, int end, int) {
        Workspace ws(p);
        for (int i = begin; i < end; ++i)
            change[i] = searchRow(p, state, tables, i, thorough[i] != 0, &tauRows[i * p.sources],
                                  &aRows[i * p.sources], cost(i), ws);
    });
    for (int i = 0; i < p.rows; ++i)
        for (int j = 0; j < p.sources; ++j) {
            T(i, j) = tauRows[i * p.sources + j];
            A(i, j) = aRows[i * p.sources + j];
        }
    state.A = A;
    state.T = T;
    state.rowCost = cost;
    return *std::max_element(change.begin(), change.end());
}

// Step (a): per bin k, S(k) = argmin sum_i |x_i(k) - sum_j a_ij e^{-i w_k tau_ij} S_j(k)|^2.
void updateSources(const Problem& p, State& state) {
    const int n = p.sources, K = p.bins;
    const int chunks = (p.rows + kSourceChunk - 1) / kSourceChunk;
    const std::size_t perChunk = static_cast<std::size_t>(K * (n * n + n));
    std::vector<cd> partial(perChunk * static_cast<std::size_t>(chunks), cd(0, 0));
    parallelFor(chunks, p.threads, [&](int begin, int end, int) {
        std::vector<cd> phasor(static_cast<std::size_t>(n * K));
        std::vector<cd> ones(static_cast<std::size_t>(n * K), cd(1, 0));
        double tau[kMaxSources];
        for (int c = begin; c < end; ++c) {
            cd* normal = &partial[perChunk * c];
            cd* rhs = normal + K * n * n;
            const int first = c * kSourceChunk, last = std::min(p.rows, first + kSourceChunk);
            for (int i = first; i < last; ++i) {
                for (int j = 0; j < n; ++j) tau[j] = state.T(i, j);
                delaySources(p, ones.data(), tau, n, phasor.data());
                const cd* x = p.spectra.data() + static_cast<std::ptrdiff_t>(i) * K;
                for (int k = 0; k < K; ++k) {
                    cd B[kMaxSources];
                    for (int j = 0; j < n; ++j) B[j] = state.A(i, j) * phasor[j * K + k];
                    cd* N = normal + k * n * n;
                    for (int j = 0; j < n; ++j) {
                        const cd bj = std::conj(B[j]);
                        for (int l = 0; l < n; ++l) N[j * n + l] += bj * B[l];
                        rhs[k * n + j] += bj * x[k];
                    }
                }
            }
        }
    });
    for (int c = 1; c < chunks; ++c)
        for (std::size_t e = 0; e < perChunk; ++e) partial[e] += partial[perChunk * c + e];
    const cd* normal = partial.data();
    const cd* rhs = normal + K * n * n;
    for (int k = 0; k < K; ++k) {
        Eigen::MatrixXcd N(n, n);
        Eigen::VectorXcd r(n);
        for (int j = 0; j < n; ++j) {
            r(j) = rhs[k * n + j];
            for (int l = 0; l < n; ++l) N(j, l) = normal[k * n * n + j * n + l];
        }
        Eigen::VectorXcd s;
        Eigen::LDLT<Eigen::MatrixXcd> ldlt(N);
        const double scale = N.diagonal().real().maxCoeff();
        if (scale > 0 && ldlt.info() == Eigen::Success && ldlt.vectorD().real().minCoeff() > 1e-12 * scale) {
            s = ldlt.solve(r);
        } else {
            Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXcd> cod(N);
            cod.setThreshold(1e-12);
            s = scale > 0 ? Eigen::VectorXcd(cod.solve(r)) : Eigen::VectorXcd::Zero(n);
        }
        for (int j = 0; j < n; ++j) state.S(j, k) = s(j);
    }
}

void computeCosts(const Problem& p, State& state) {
    state.rowCost.resize(p.rows);
    parallelFor(p.rows, p.threads, [&](int begin, int end, int) {
        Workspace ws(p);
        double tau[kMaxSources];
        SmallVector a(p.sources);
        for (int i = begin; i < end; ++i) {
            for (int j = 0; j < p.sources; ++j) {
                tau[j] = state.T(i, j);
                a(j) = state.A(i, j);
            }
            delaySources(p, state.S.data(), tau, p.sources, ws.delayed.data());
            state.rowCost(i) = residualCost(p, i, a, ws);
        }
    });
}

// The model is unchanged by s_j(t) -> s_j(t - c) with tau_ij -> tau_ij - c, by scaling s_j
// against a_.j and (without positivity) by a joint sign flip. Each source is centred on the
// middle of the shortest arc holding its delays (so a delay bound stays satisfied), scaled to
// unit RMS, and signed so that its weights sum to >= 0.
void normalise(const Problem& p, State& state) {
    const int P = p.period;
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
            const double shift = centre;
            for (int k = 0; k < p.bins; ++k) state.S(j, k) *= std::polar(1.0, -p.omega[k] * shift);
            for (int i = 0; i < p.rows; ++i) state.T(i, j) = clampDelay(p, wrapDelay(state.T(i, j) - shift, P));
        }
        const double rms = std::sqrt(state.S.row(j).squaredNorm() / P);
        if (rms > 0) {
            state.S.row(j) /= rms;
            state.A.col(j) *= rms;
        }
        if (!p.positive && state.A.col(j).sum() < 0) {
            state.S.row(j) *= -1.0;
            state.A.col(j) *= -1.0;
        }
    }
}

// Step I: |x_i(k)|^2 ~ sum_j |a_ij|^2 |S_j(k)|^2 by NMF gives the weights' and sources'
// magnitudes; the source phases come from step (a) at the starting delays (the paper starts at
// tau = 0; later restarts draw random delays).
State initialise(const Problem& p, int nmfIterations, std::uint64_t seed, bool zeroDelays) {
    const int n = p.sources;
    SeededRandom random(seed);
    const NmfResult nmf = nonNegativeFactorisation(p.spectra.cwiseAbs2(), n, nmfIterations, random.next());
    State state;
    state.A = nmf.W.cwiseSqrt();
    state.T = Eigen::MatrixXd::Zero(p.rows, n);
    if (!zeroDelays)
        for (int i = 0; i < p.rows; ++i)
            for (int j = 0; j < n; ++j) state.T(i, j) = random.uniform(-p.bound, p.bound);
    state.S = RowMajorComplex::Zero(n, p.bins);
    updateSources(p, state);
    for (int j = 0; j < n; ++j)
        for (int k = 0; k < p.bins; ++k) {
            const double magnitude = std::sqrt(nmf.H(j, k));
            const double phase = std::abs(state.S(j, k)) > 0 ? std::arg(state.S(j, k)) : 0.0;
            state.S(j, k) = std::polar(magnitude, phase);
        }
    normalise(p, state);
    computeCosts(p, state);
    return state;
}

struct RestartOutcome {
    State state;
    std::vector<IterationRecord> history;
    StopReason stop = StopReason::IterationLimit;
};

double vafOf(const Problem& p, double cost) { return p.totalVariance > 0 ? 1.0 - cost / p.totalVariance : 1.0; }

// Every few iterations all rows get the thorough delay search: the sources have moved since the
// rows last settled, and a basin that was best before may no longer be.
bool thoroughIteration(int iteration) { return iteration % 8 == 0; }

// Coarse-to-fine in frequency: the delay cost surface of the lowest harmonics has few, wide
// minima, so the first iterations fit harmonics 1..k for growing k before the full band.
void continuation(const Problem& full, const Eigen::MatrixXd& centred, const SeparationOptions& options, State& state) {
    const int k0 = 2, perStage = 3;
    for (int k = std::min(k0, full.bins); k < full.bins; ++k) {
        const Problem coarse = makeProblem(centred, k, options);
        State s;
        s.S = state.S.leftCols(k);
        s.A = state.A;
        s.T = state.T;
        updateSources(coarse, s);
        computeCosts(coarse, s);
        for (int it = 0; it < perStage; ++it) {
            updateRows(coarse, s, false);
            normalise(coarse, s);
            updateSources(coarse, s);
            computeCosts(coarse, s);
        }
        state.A = s.A;
        state.T = s.T;
    }
    updateSources(full, state);
    normalise(full, state);
    computeCosts(full, state);
}

RestartOutcome runRestart(const Problem& p, const Eigen::MatrixXd& centred, const SeparationOptions& options,
                          int restart, bool& cancelled) {
    RestartOutcome out;
    out.state = initialise(p, options.nmfIterations, SeededRandom::mix(options.seed + static_cast<std::uint64_t>(restart)),
                           restart == 0);
    continuation(p, centred, options, out.state);
    double cost = out.state.cost();
    out.history.push_back({0, cost, vafOf(p, cost), 0.0});
    if (options.progress && !options.progress({restart, 0, cost, vafOf(p, cost)})) {
        cancelled = true;
        out.stop = StopReason::Cancelled;
        return out;
    }
    // An exact fit leaves only rounding: ||X||^2 * (a few ulps)^2.
    const double exact = 1e-26 * p.totalVariance;
    for (int iteration = 1; iteration <= options.maxIterations; ++iteration) {
        if (cost <= exact) {
            out.stop = StopReason::ExactFit;
            break;
        }
        const double change = updateRows(p, out.state, thoroughIteration(iteration));
        updateSources(p, out.state);
        normalise(p, out.state);
        computeCosts(p, out.state);
        const double previous = cost;
        cost = out.state.cost();
        out.history.push_back({iteration, cost, vafOf(p, cost), change});
        if (options.progress && !options.progress({restart, iteration, cost, vafOf(p, cost)})) {
            cancelled = true;
            out.stop = StopReason::Cancelled;
            return out;
        }
        if (cost <= exact) {
            out.stop = StopReason::ExactFit;
            break;
        }
        if (previous - cost <= options.tolerance * previous) {
            out.stop = StopReason::Converged;
            break;
        }
    }
    return out;
}

void validate(const Eigen::MatrixXd& X, const SeparationOptions& options, const char* who) {
    const std::string w = who;
    if (X.rows() < 1 || X.cols() < 3)
        throw std::invalid_argument(w + ": X must have at least 1 row and 3 samples, got " + std::to_string(X.rows()) +
                                    " x " + std::to_string(X.cols()));
    for (Eigen::Index i = 0; i < X.rows(); ++i)
        for (Eigen::Index t = 0; t < X.cols(); ++t)
            if (!std::isfinite(X(i, t)))
                throw std::invalid_argument(w + ": X(" + std::to_string(i) + ", " + std::to_string(t) + ") is not finite");
    if (options.sources < 1 || options.sources > kMaxSources || options.sources > X.rows())
        throw std::invalid_argument(w + ": sources = " + std::to_string(options.sources) + " must be between 1 and " +
                                    std::to_string(std::min<Eigen::Index>(kMaxSources, X.rows())));
    if (options.restarts < 1) throw std::invalid_argument(w + ": restarts must be >= 1");
    if (options.maxIterations < 0) throw std::invalid_argument(w + ": maxIterations must be >= 0");
    if (options.threads < 1) throw std::invalid_argument(w + ": threads must be >= 1");
    if (options.delayCandidates < 1) throw std::invalid_argument(w + ": delayCandidates must be >= 1");
    if (!(options.tolerance >= 0)) throw std::invalid_argument(w + ": tolerance must be >= 0");
    if (!std::isfinite(options.maxDelay)) throw std::invalid_argument(w + ": maxDelay must be finite");
    if (options.nmfIterations < 0) throw std::invalid_argument(w + ": nmfIterations must be >= 0");
}

// Mean-removed rows, zero-padded to twice their length for non-periodic data.
Eigen::MatrixXd centredRows(const Eigen::MatrixXd& X, const Eigen::VectorXd& means, bool periodic) {
    const Eigen::Index N = X.cols();
    Eigen::MatrixXd centred = Eigen::MatrixXd::Zero(X.rows(), periodic ? N : 2 * N);
    centred.leftCols(N) = X.colwise() - means;
    return centred;
}

int chooseBandLimit(int requested, int period, const char* who) {
    const int highest = (period - 1) / 2;  // strictly below Nyquist: a delayed Nyquist term is not real
    if (requested < 0 || requested > highest)
        throw std::invalid_argument(std::string(who) + ": bandLimit " + std::to_string(requested) +
                                    " must be between 1 and " + std::to_string(highest) + " (0 = all)");
    return requested == 0 ? highest : requested;
}

SourceSignals toSignals(const Problem& p, const RowMajorComplex& S) {
    SourceSignals out;
    out.period = p.period;
    out.coefficients = Eigen::MatrixXcd::Zero(p.sources, p.bins + 1);
    const double scale = std::sqrt(p.period / 2.0);
    for (int j = 0; j < p.sources; ++j)
        for (int k = 0; k < p.bins; ++k) out.coefficients(j, k + 1) = scale * S(j, k);
    return out;
}

}  // namespace

const char* stopReasonName(StopReason reason) {
    switch (reason) {
        case StopReason::Converged: return "converged";
        case StopReason::IterationLimit: return "iteration limit";
        case StopReason::ExactFit: return "exact fit";
        case StopReason::Cancelled: return "cancelled";
    }
    return "unknown";
}

double SourceSignals::value(int source, double t) const {
    if (source < 0 || source >= count())
        throw std::out_of_range("SourceSignals::value: source " + std::to_string(source) + " is outside 0.." +
                                std::to_string(count() - 1));
    double sum = coefficients(source, 0).real();
    for (int k = 1; k <= bandLimit(); ++k)
        sum += 2.0 * (coefficients(source, k) * std::polar(1.0, 2.0 * kPi * k * t / period)).real();
    return sum / period;
}

Eigen::MatrixXd SourceSignals::sample(int samplesPerCycle) const {
    if (samplesPerCycle < 1) throw std::invalid_argument("SourceSignals::sample: samplesPerCycle must be >= 1");
    Eigen::MatrixXd out(count(), samplesPerCycle);
    for (int j = 0; j < count(); ++j)
        for (int u = 0; u < samplesPerCycle; ++u)
            out(j, u) = value(j, static_cast<double>(u) * period / samplesPerCycle);
    return out;
}

Eigen::MatrixXd reconstructRows(const SourceSignals& sources, const Eigen::MatrixXd& weights,
                                const Eigen::MatrixXd& delays, const Eigen::VectorXd& rowMeans, int samples) {
    const int n = sources.count(), K = sources.bandLimit(), P = sources.period;
    if (weights.cols() != n || delays.cols() != n || weights.rows() != delays.rows() || rowMeans.size() != weights.rows())
        throw std::invalid_argument("reconstructRows: weights, delays and row means do not match the sources");
    if (samples < 1 || samples > P || 2 * K >= P)
        throw std::invalid_argument("reconstructRows: samples must be 1.." + std::to_string(P));
    FourierPlan plan(static_cast<std::size_t>(P));
    Spectrum scratch;
    std::vector<cd> low(static_cast<std::size_t>(K + 1));
    std::vector<double> signal(static_cast<std::size_t>(P));
    Eigen::MatrixXd out(weights.rows(), samples);
    for (Eigen::Index i = 0; i < weights.rows(); ++i) {
        std::fill(low.begin(), low.end(), cd(0, 0));
        for (int j = 0; j < n; ++j)
            for (int k = 0; k <= K; ++k)
                low[k] += weights(i, j) * std::polar(1.0, -2.0 * kPi * k * delays(i, j) / P) * sources.coefficients(j, k);
        plan.inverseLowBins(low.data(), low.size(), signal.data(), scratch);
        for (int t = 0; t < samples; ++t) out(i, t) = signal[t] + rowMeans(i);
    }
    return out;
}

Eigen::VectorXd vafPerRow(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Xhat) {
    if (X.rows() != Xhat.rows() || X.cols() != Xhat.cols()) throw std::invalid_argument("vafPerRow: shapes differ");
    Eigen::VectorXd out(X.rows());
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
        const double total = (X.row(i).array() - X.row(i).mean()).square().sum();
        out(i) = total > 0 ? 1.0 - (X.row(i) - Xhat.row(i)).squaredNorm() / total : 1.0;
    }
    return out;
}

std::vector<double> vafByLabel(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Xhat, const std::vector<int>& labels) {
    if (X.rows() != Xhat.rows() || X.cols() != Xhat.cols()) throw std::invalid_argument("vafByLabel: shapes differ");
    if (labels.size() != static_cast<std::size_t>(X.rows()))
        throw std::invalid_argument("vafByLabel: " + std::to_string(labels.size()) + " labels for " +
                                    std::to_string(X.rows()) + " rows");
    int groups = 0;
    for (std::size_t i = 0; i < labels.size(); ++i) {
        if (labels[i] < 0) throw std::invalid_argument("vafByLabel: label of row " + std::to_string(i) + " is negative");
        groups = std::max(groups, labels[i] + 1);
    }
    std::vector<double> residual(static_cast<std::size_t>(groups), 0.0), total(residual.size(), 0.0);
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
        residual[labels[i]] += (X.row(i) - Xhat.row(i)).squaredNorm();
        total[labels[i]] += (X.row(i).array() - X.row(i).mean()).square().sum();
    }
    std::vector<double> out(residual.size());
    for (std::size_t g = 0; g < out.size(); ++g) out[g] = total[g] > 0 ? 1.0 - residual[g] / total[g] : 1.0;
    return out;
}

SeparationResult separate(const Eigen::MatrixXd& X, const SeparationOptions& options) {
    validate(X, options, "separate");
    const int N = static_cast<int>(X.cols());
    SeparationResult result;
    result.rowMeans = X.rowwise().mean();
    const Eigen::MatrixXd centred = centredRows(X, result.rowMeans, options.periodic);
    const int period = static_cast<int>(centred.cols());
    const Problem problem = makeProblem(centred, chooseBandLimit(options.bandLimit, period, "separate"), options);

    bool cancelled = false;
    RestartOutcome best;
    for (int restart = 0; restart < options.restarts && !cancelled; ++restart) {
        RestartOutcome outcome = runRestart(problem, centred, options, restart, cancelled);
        const double cost = outcome.state.cost();
        result.restartCosts.push_back(cost);
        if (restart == 0 || cost < best.state.cost()) {
            best = std::move(outcome);
            result.restartUsed = restart;
        }
    }
    result.sources = toSignals(problem, best.state.S);
    result.weights = best.state.A;
    result.delays = best.state.T;
    result.history = best.history;
    result.stopReason = cancelled ? StopReason::Cancelled : best.stop;
    result.bandLimit = problem.bins;
    result.period = period;
    result.reconstruction = reconstructRows(result.sources, result.weights, result.delays, result.rowMeans, N);
    result.cost = (X - result.reconstruction).squaredNorm();
    result.vafPerRow = vafPerRow(X, result.reconstruction);
    const double total = (X.colwise() - result.rowMeans).squaredNorm();
    result.vaf = total > 0 ? 1.0 - result.cost / total : 1.0;
    return result;
}

RowFit fitRowsToSources(const Eigen::MatrixXd& X, const SourceSignals& sources, const SeparationOptions& options) {
    SeparationOptions rowOptions = options;
    rowOptions.sources = sources.count();
    validate(X, rowOptions, "fitRowsToSources");
    const int N = static_cast<int>(X.cols());
    const int period = options.periodic ? N : 2 * N;
    if (sources.period != period)
        throw std::invalid_argument("fitRowsToSources: the sources have period " + std::to_string(sources.period) +
                                    ", the rows need " + std::to_string(period) +
                                    (options.periodic ? " (periodic)" : " (zero-padded)"));
    RowFit fit;
    fit.rowMeans = X.rowwise().mean();
    const Problem problem =
        makeProblem(centredRows(X, fit.rowMeans, options.periodic), sources.bandLimit(), rowOptions);
    State state;
    state.S.resize(problem.sources, problem.bins);
    const double scale = std::sqrt(2.0 / period);
    for (int j = 0; j < problem.sources; ++j)
        for (int k = 0; k < problem.bins; ++k) state.S(j, k) = scale * sources.coefficients(j, k + 1);
    state.A = Eigen::MatrixXd::Zero(problem.rows, problem.sources);
    state.T = Eigen::MatrixXd::Zero(problem.rows, problem.sources);
    state.rowCost = problem.energy;  // zero weights explain nothing
    // Two passes of the row search: the first finds the basin, the second finishes the refinement.
    for (int pass = 0; pass < 2; ++pass) updateRows(problem, state, pass == 0);
    fit.weights = state.A;
    fit.delays = state.T;
    fit.reconstruction = reconstructRows(sources, fit.weights, fit.delays, fit.rowMeans, N);
    fit.vafPerRow = vafPerRow(X, fit.reconstruction);
    const double total = (X.colwise() - fit.rowMeans).squaredNorm();
    fit.vaf = total > 0 ? 1.0 - (X - fit.reconstruction).squaredNorm() / total : 1.0;
    return fit;
}

}  // namespace anechoic
