#include "separation.hpp"

#include "nmf.hpp"
#include "parallel_for.hpp"
#include "portable_math.hpp"
#include "seeded_random.hpp"
#include "small_solve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace anechoic {

namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxSources = kMaxSmallSolve / 2;  // the Gauss-Newton system has 2 unknowns per source
constexpr int kRowChunk = 64;               // rows per partial sum in step (a): fixed, so sums do not depend on threads
constexpr double kNegligibleGain = 1e-13;   // relative cost decrease below which a row's refinement stops
constexpr int kKeptConfigs = 3;             // integer configurations polished and refined per row search
constexpr int kReplacementRounds = 4;       // source replacements tried after convergence (each tries every source)
constexpr double kReplacementGain = 1e-6;   // relative cost decrease a replacement must bring to be kept
constexpr std::size_t kPlateauWindow = 25;  // iterations over which a fit must gain kPlateauGain (relative)
constexpr double kPlateauGain = 1e-3;
constexpr char kExhaustiveSearch = 2;          // a row's entry in updateRows' search mask: also try every placement
constexpr int kWidePeaks = 8;                  // peaks per source in the wide search before a fit stops
constexpr double kExhaustiveBudget = 2e6;      // placements x n^2 one row's exhaustive search may try (~10 ms)
constexpr double kPolishShare = 0.1;           // of the restarts' work, the most the polish may spend
constexpr double kWorkPerRowIteration = 1000;  // one row's share of an iteration, in exhaustive work units (measured)
constexpr double kExhaustivePassBudget = 1e7;  // the same over all rows of one pass (~0.1 s), the worst rows first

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
cd unitPhasor(double angle) { return {portable::portableCos(angle), portable::portableSin(angle)}; }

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

// The DFT by the portable twiddle table (a few bins of short rows: cheaper than it sounds, and
// bit-identical across builds, unlike the library FFT whose twiddles come from std::exp).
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
    const int P = p.period, K = p.bins;
    p.unitCos.resize(P);
    p.unitSin.resize(P);
    for (int m = 0; m < P; ++m) {
        p.unitCos[m] = portable::portableCos(2.0 * kPi * m / P);
        p.unitSin[m] = portable::portableSin(2.0 * kPi * m / P);
    }
    p.omega.resize(K);
    for (int k = 1; k <= K; ++k) p.omega[k - 1] = 2.0 * kPi * k / P;
    p.spectra.assign(static_cast<std::size_t>(p.rows) * K, cd(0, 0));
    p.energy.resize(p.rows);
    const double scale = std::sqrt(2.0 / P);
    for (int i = 0; i < p.rows; ++i) {
        double e = 0;
        for (int t = 0; t < P; ++t) e += centred(i, t) * centred(i, t);
        p.energy[i] = e;
        for (int k = 1; k <= K; ++k) {
            double re = 0, im = 0;
            for (int t = 0; t < P; ++t) {
                const int m = static_cast<int>((static_cast<long long>(k) * t) % P);
                re += centred(i, t) * p.unitCos[m];
                im -= centred(i, t) * p.unitSin[m];
            }
            p.spectra[static_cast<std::size_t>(i) * K + k - 1] = cd(scale * re, scale * im);
        }
        p.totalVariance += e;
    }
    const int reach = static_cast<int>(std::floor(p.bound));
    if (p.bounded) {
        for (int d = -reach; d <= reach; ++d) p.grid.push_back(d);
    } else {
        for (int d = -((P - 1) / 2); d <= P / 2; ++d) p.grid.push_back(d);
    }
    p.cycleCos.resize(static_cast<std::size_t>(K) * P);
    p.cycleSin.resize(p.cycleCos.size());
    for (int k = 1; k <= K; ++k)
        for (int d = 0; d < P; ++d) {
            const int m = static_cast<int>((static_cast<long long>(k) * d) % P);
            p.cycleCos[(k - 1) * P + d] = p.unitCos[m];
            p.cycleSin[(k - 1) * P + d] = p.unitSin[m];
        }
    const int G = static_cast<int>(p.grid.size());
    p.gridCos.resize(static_cast<std::size_t>(K) * G);
    p.gridSin.resize(p.gridCos.size());
    for (int k = 1; k <= K; ++k)
        for (int g = 0; g < G; ++g) {
            const int m = wrapIndex(static_cast<long long>(k) * p.grid[g], P);
            p.gridCos[(k - 1) * G + g] = p.unitCos[m];
            p.gridSin[(k - 1) * G + g] = p.unitSin[m];
        }
    return p;
}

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

double clampDelay(const Problem& p, double tau) {
    if (p.bounded) return std::min(p.bound, std::max(-p.bound, tau));
    return wrapDelay(tau, p.period);
}

// e^{-i w_1 tau}: the table entry of the nearest integer delay times a Taylor series of the
// fractional rest (|w_1 f| <= pi / P; ten terms are exact to rounding for P >= 32). Cheaper than
// the portable sine and cosine in the inner loops, and as portable (only +, -, *).
cd delayPhasor(const Problem& p, double tau) {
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
void delaySources(const Problem& p, const cd* S, const double* tau, int count, cd* out) {
    for (int j = 0; j < count; ++j) {
        const cd step = delayPhasor(p, tau[j]);
        cd phasor = step;
        for (int k = 0; k < p.bins; ++k) {
            out[j * p.bins + k] = mul(phasor, S[j * p.bins + k]);
            phasor = mul(phasor, step);
        }
    }
}

double solveWeights(const Problem& p, int n, const double* G, const double* b, double* a) {
    return p.positive ? smallNonNegativeLeastSquares(n, G, b, a) : smallLeastSquares(n, G, b, a);
}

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

// How one row's exhaustive search goes: every integer placement, every placement of each pair of
// sources (the others held), or none, whichever first keeps its work (placements x n^2) under
// kExhaustiveBudget. Signed weights only: with positive ones the beam search already places
// every row of the ground truth, and an NNLS per placement costs several times a least-squares
// solve (in wasm the polish of the paper-scale benchmark took 0.6 s instead of 0.1).
enum class ExhaustiveMode { None, AllPlacements, PairPlacements };
struct ExhaustivePlan {
    ExhaustiveMode mode = ExhaustiveMode::None;
    double work = 0;  // per row
};

ExhaustivePlan exhaustivePlan(const Problem& p) {
    if (p.positive) return {};
    const double G = static_cast<double>(p.grid.size()), n = p.sources;
    const double all = std::pow(G, n) * n * n, pairs = 0.5 * n * (n - 1) * G * G * n * n;
    if (all <= kExhaustiveBudget) return {ExhaustiveMode::AllPlacements, all};
    if (pairs <= kExhaustiveBudget) return {ExhaustiveMode::PairPlacements, pairs};
    return {};
}

// Step (b) for one row, with its scratch space. The row's weights and delays minimise
// ||x_i - sum_j a_ij s_j(. - tau_ij)||^2 given the sources.
class RowSearch {
public:
    RowSearch(const Problem& p, const std::vector<cd>& S, const std::vector<double>& lag, int peaks)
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

    // Exact cost of the weights a at the delays tau.
    double costAt(int i, const double* tau, const double* a) {
        delaySources(p_, S_, tau, n_, delayed_.data());
        return residualCost(i, a, delayed_.data());
    }

    // Optimal weights at the delays tau; returns the exact cost.
    double solve(int i, const double* tau, double* a) { return solveAt(i, tau, a, delayed_.data()); }

    // Optimal weights at the delays tau; returns the exact cost. Fills `delayed`.
    double solveAt(int i, const double* tau, double* a, cd* delayed) {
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

    // Gauss-Newton (Levenberg-damped) on the continuous delays, the weights re-solved exactly
    // after every step (variable projection); a step is taken only if it lowers the cost.
    // `fresh`: the last solveAt was for (tau, a) into delayed_, so delayed_ and residual_ hold them.
    double refine(int i, double* tau, double* a, double cost, int maxSteps, bool fresh) {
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

    // Global search over integer delays: the strongest peaks of each source's cross-correlation
    // with the row combined jointly (every weight refitted), the best few configurations
    // polished by coordinate moves over the whole grid and by a common shift of the row, then
    // refined continuously. Returns the best cost found; tau, a hold its parameters.
    double search(int i, double* tau, double* a, double cost, bool exhaustive) {
        const int n = n_, K = K_, G = G_;
        const cd* x = p_.row(i);
        // c_j(d) = <s_j(. - d), x_i> on the grid.
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < K; ++k) product_[j * K + k] = mulConj(S_[j * K + k], x[k]);
        for (int j = 0; j < n; ++j) {
            double* c = &correlation_[j * G];
            for (int g = 0; g < G; ++g) c[g] = 0;
            for (int k = 0; k < K; ++k) {
                const double zr = product_[j * K + k].real(), zi = product_[j * K + k].imag();
                const double* cs = &p_.gridCos[k * G];
                const double* sn = &p_.gridSin[k * G];
                for (int g = 0; g < G; ++g) c[g] += zr * cs[g] - zi * sn[g];
            }
        }
        int current[kMaxSources];
        for (int j = 0; j < n; ++j) current[j] = toGridIndex(tau[j]);
        struct Config {
            int g[kMaxSources];
            double a[kMaxSources];
            double cost;
        };
        Config best[kKeptConfigs];
        int kept = 0;
        auto offer = [&](const int* g, const double* w, double c) {
            for (int q = 0; q < kept; ++q) {
                bool same = true;
                for (int j = 0; j < n && same; ++j) same = best[q].g[j] == g[j];
                if (same) return;
            }
            int slot = kept;
            if (kept == kKeptConfigs) {
                if (c >= best[kKeptConfigs - 1].cost) return;
                slot = kKeptConfigs - 1;
            } else {
                ++kept;
            }
            for (int j = 0; j < n; ++j) {
                best[slot].g[j] = g[j];
                best[slot].a[j] = w[j];
            }
            best[slot].cost = c;
            for (int q = slot; q > 0 && best[q].cost < best[q - 1].cost; --q) std::swap(best[q], best[q - 1]);
        };
        double w[kMaxSources];
        offer(current, w, integerCost(i, current, w));
        beamSearch(i, offer);
        if (exhaustive) {
            int base[kMaxSources];
            for (int j = 0; j < n; ++j) base[j] = best[0].g[j];
            exhaustiveSearch(i, base, offer);
        }
        // Polish, then refine the integer configurations that differ from the current delays:
        // a few steps each (half a sample of grid misalignment can hide the true basin), and
        // the winner to convergence.
        double winnerTau[kMaxSources], winnerA[kMaxSources];
        double winnerCost = std::numeric_limits<double>::infinity();
        for (int q = 0; q < kept; ++q) {
            polish(i, best[q].g, best[q].a, best[q].cost);
            bool elsewhere = false;
            for (int j = 0; j < n; ++j) elsewhere = elsewhere || best[q].g[j] != current[j];
            if (!elsewhere) continue;
            double t2[kMaxSources], a2[kMaxSources];
            for (int j = 0; j < n; ++j) t2[j] = p_.grid[best[q].g[j]];
            double c2 = solveAt(i, t2, a2, delayed_.data());
            c2 = refine(i, t2, a2, c2, 2, true);
            if (c2 < winnerCost) {
                winnerCost = c2;
                for (int j = 0; j < n; ++j) {
                    winnerTau[j] = t2[j];
                    winnerA[j] = a2[j];
                }
            }
        }
        if (winnerCost < 2.0 * cost) winnerCost = refine(i, winnerTau, winnerA, winnerCost, 8, false);
        if (winnerCost < cost) {
            cost = winnerCost;
            for (int j = 0; j < n; ++j) {
                tau[j] = winnerTau[j];
                a[j] = winnerA[j];
            }
        }
        return cost;
    }

private:
    double residualCost(int i, const double* a, const cd* delayed) {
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

    int toGridIndex(double tau) const {
        long long d = std::llround(tau);
        if (p_.bounded)
            d = std::max<long long>(p_.grid.front(), std::min<long long>(p_.grid.back(), d));
        else
            d = static_cast<long long>(wrapDelay(static_cast<double>(d), p_.period));
        if (d < p_.grid.front()) d += p_.period;
        if (d > p_.grid.back()) d -= p_.period;
        return static_cast<int>(d - p_.grid.front());
    }

    // <s_j(. - d_j), s_l(. - d_l)> for grid indices gj, gl (the grid is consecutive integers).
    double lag(int j, int l, int gj, int gl) const { return gridLag_[(j * n_ + l) * (2 * G_ - 1) + gj - gl + G_ - 1]; }

    // rho(e) = c_j(e) - sum_{l in use, a_l != 0} a_l <s_j(. - e), s_l(. - g_l)> over the grid: the
    // correlation of source j with the row's residual after the other placed sources. One
    // contiguous pass per placed source (the lags of a fixed g_l are consecutive in gridLag_),
    // subtracting in source order as a per-element loop would.
    void residualCorrelation(int j, const bool* use, const double* a, const int* g, double* rho) const {
        const double* c = &correlation_[j * G_];
        bool first = true;
        for (int l = 0; l < n_; ++l) {
            if (!use[l] || a[l] == 0) continue;
            const double w = a[l];
            const double* row = &gridLag_[(j * n_ + l) * (2 * G_ - 1) - g[l] + G_ - 1];  // row[e] = lag(j, l, e, g_l)
            if (first)
                for (int e = 0; e < G_; ++e) rho[e] = c[e] - w * row[e];
            else
                for (int e = 0; e < G_; ++e) rho[e] -= w * row[e];
            first = false;
        }
        if (first)
            for (int e = 0; e < G_; ++e) rho[e] = c[e];
    }

    double integerCost(int i, const int* g, double* w) const {
        double G[kMaxSources * kMaxSources], b[kMaxSources];
        for (int j = 0; j < n_; ++j) {
            b[j] = correlation_[j * G_ + g[j]];
            for (int l = 0; l < n_; ++l) G[j * n_ + l] = lag(j, l, g[j], g[l]);
        }
        return p_.energy[i] + solveWeights(p_, n_, G, b, w);
    }

    // Appends the `want` highest local maxima of the score (c for positive weights, |c| else).
    void topPeaks(const double* c, int want, int* out, int& count) {
        const int G = G_;
        std::pair<double, int> top[kMaxSmallSolve];
        int found = 0;
        double* score = peakScore_.data();
        if (p_.positive)
            for (int g = 0; g < G; ++g) score[g] = c[g];
        else
            for (int g = 0; g < G; ++g) score[g] = std::abs(c[g]);
        for (int g = 0; g < G; ++g) {
            const double s = score[g];
            const double left = g > 0 ? score[g - 1] : (p_.bounded ? -1.0 : score[G - 1]);
            const double right = g + 1 < G ? score[g + 1] : (p_.bounded ? -1.0 : score[0]);
            if (!(s >= left && s > right) || s <= 0) continue;
            if (found < want) {
                top[found++] = {s, g};
            } else if (s > top[found - 1].first) {
                top[found - 1] = {s, g};
            } else {
                continue;
            }
            for (int q = found - 1; q > 0 && top[q].first > top[q - 1].first; --q) std::swap(top[q], top[q - 1]);
        }
        for (int q = 0; q < found; ++q) {
            bool duplicate = false;
            for (int e = 0; e < count; ++e) duplicate = duplicate || out[e] == top[q].second;
            if (!duplicate) out[count++] = top[q].second;
        }
    }

    // A partial placement of the beam search: the delays of the placed sources (use) and their
    // refitted weights.
    struct Partial {
        int g[kMaxSources];
        bool use[kMaxSources];
        double a[kMaxSources];
        double cost;
    };

    // Beam search over integer delays (matching pursuit with backtracking): sources are placed
    // one at a time, every partial placement extended by the strongest peaks of each free
    // source's correlation with the residual of the placed ones, scored with all placed weights
    // refitted; the best few survive each level. Sequential placement finds a weak source that
    // the raw correlation hides under a strong one; the beam keeps a half-cycle shift with a sign
    // flip, or two sources swapping roles, alive instead of deciding greedily.
    template <typename Offer>
    void beamSearch(int i, const Offer& offer) {
        const int n = n_, G = G_;
        const int peaks = peaks_;
        const std::size_t width = static_cast<std::size_t>(4 * peaks);
        beam_.assign(1, Partial{});
        Partial& root = beam_[0];
        for (int j = 0; j < n; ++j) {
            root.g[j] = 0;
            root.use[j] = false;
            root.a[j] = 0;
        }
        root.cost = p_.energy[i];
        std::vector<double>& rho = score_;
        rho.resize(static_cast<std::size_t>(G));
        for (int level = 0; level < n; ++level) {
            next_.clear();
            keys_.clear();
            for (const Partial& partial : beam_)
                for (int j = 0; j < n; ++j) {
                    if (partial.use[j]) continue;
                    residualCorrelation(j, partial.use, partial.a, partial.g, rho.data());
                    int top[kMaxSmallSolve];
                    int count = 0;
                    topPeaks(rho.data(), peaks, top, count);
                    for (int c = 0; c < count; ++c) {
                        Partial child = partial;
                        child.g[j] = top[c];
                        child.use[j] = true;
                        // The same placement reached in another order has the same cost and
                        // weights (the sums run in source order): evaluate it once.
                        const std::uint64_t key = placementKey(child);
                        bool seen = false;
                        for (std::size_t q = 0; q < next_.size() && !seen; ++q)
                            seen = keys_[q] == key && samePlacement(next_[q], child);
                        if (seen) continue;
                        child.cost = subsetCost(i, child);
                        next_.push_back(child);
                        keys_.push_back(key);
                    }
                }
            if (next_.empty()) break;
            // Stable insertion sort of indices by cost (a few dozen children: no allocation,
            // no moves of whole partials).
            order_.resize(next_.size());
            for (std::size_t q = 0; q < next_.size(); ++q) {
                std::size_t at = q;
                for (; at > 0 && next_[q].cost < next_[order_[at - 1]].cost; --at) order_[at] = order_[at - 1];
                order_[at] = static_cast<int>(q);
            }
            beam_.clear();
            for (int index : order_) {
                beam_.push_back(next_[index]);
                if (beam_.size() == width) break;
            }
        }
        for (const Partial& partial : beam_) {
            bool complete = true;
            for (int j = 0; j < n; ++j) complete = complete && partial.use[j];
            if (complete) {
                offer(partial.g, partial.a, partial.cost);  // subsetCost of all sources is integerCost
                continue;
            }
            int g[kMaxSources];
            double w[kMaxSources];
            for (int j = 0; j < n; ++j) g[j] = partial.use[j] ? partial.g[j] : 0;
            offer(g, w, integerCost(i, g, w));
        }
    }

    // The placements of exhaustivePlan (pairs around where `base` has the others): the
    // configurations no correlation peak points to (with the true sources, the beam search alone
    // misplaces 3 of 60 rows in one ground-truth case).
    template <typename Offer>
    void exhaustiveSearch(int i, const int* base, const Offer& offer) {
        const int n = n_, G = G_;
        int g[kMaxSources];
        double w[kMaxSources];
        const ExhaustiveMode mode = exhaustivePlan(p_).mode;
        if (mode == ExhaustiveMode::AllPlacements) {
            long long combinations = 1;
            for (int j = 0; j < n; ++j) combinations *= G;
            for (int j = 0; j < n; ++j) g[j] = 0;
            for (long long c = 0; c < combinations; ++c) {
                offer(g, w, integerCost(i, g, w));
                for (int j = 0; j < n && ++g[j] == G; ++j) g[j] = 0;
            }
        } else if (mode == ExhaustiveMode::PairPlacements) {
            for (int j = 0; j < n; ++j)
                for (int l = j + 1; l < n; ++l) {
                    for (int m = 0; m < n; ++m) g[m] = base[m];
                    for (g[j] = 0; g[j] < G; ++g[j])
                        for (g[l] = 0; g[l] < G; ++g[l]) offer(g, w, integerCost(i, g, w));
                }
        }
    }

    std::uint64_t placementKey(const Partial& partial) const {
        std::uint64_t key = 1469598103934665603ull;
        for (int j = 0; j < n_; ++j)
            key = (key ^ static_cast<std::uint64_t>(partial.use[j] ? partial.g[j] + 1 : 0)) * 1099511628211ull;
        return key;
    }

    bool samePlacement(const Partial& x, const Partial& y) const {
        for (int j = 0; j < n_; ++j)
            if (x.use[j] != y.use[j] || (x.use[j] && x.g[j] != y.g[j])) return false;
        return true;
    }

    // Cost with only the placed sources (the others' weights zero); fills partial.a.
    double subsetCost(int i, Partial& partial) const {
        int index[kMaxSources];
        int m = 0;
        for (int j = 0; j < n_; ++j)
            if (partial.use[j]) index[m++] = j;
        double G[kMaxSources * kMaxSources], b[kMaxSources], w[kMaxSources];
        for (int u = 0; u < m; ++u) {
            b[u] = correlation_[index[u] * G_ + partial.g[index[u]]];
            for (int v = 0; v < m; ++v)
                G[u * m + v] = lag(index[u], index[v], partial.g[index[u]], partial.g[index[v]]);
        }
        const double objective = solveWeights(p_, m, G, b, w);
        for (int j = 0; j < n_; ++j) partial.a[j] = 0;
        for (int u = 0; u < m; ++u) partial.a[index[u]] = w[u];
        return p_.energy[i] + objective;
    }

    // Coordinate moves: each delay over the whole grid scored on the correlation with the
    // residual of the other sources (the exact gain with only its own weight refitted), the
    // winner checked with all weights refitted; then the whole row shifted together.
    void polish(int i, int* g, double* a, double& cost) {
        const int n = n_, G = G_, P = p_.period;
        int trial[kMaxSources];
        double tw[kMaxSources];
        auto consider = [&]() {
            const double c = integerCost(i, trial, tw);
            if (c < cost) {
                cost = c;
                for (int j = 0; j < n; ++j) {
                    g[j] = trial[j];
                    a[j] = tw[j];
                }
                return true;
            }
            return false;
        };
        for (int sweep = 0; sweep < 3; ++sweep) {
            bool moved = false;
            for (int j = 0; j < n; ++j) {
                const double self = lag(j, j, 0, 0);
                if (self <= 0) continue;
                int top = g[j];
                double topScore = -1;
                bool others[kMaxSources];
                for (int l = 0; l < n; ++l) others[l] = l != j;
                double* rho = score_.data();
                residualCorrelation(j, others, a, g, rho);
                for (int e = 0; e < G; ++e) {
                    const double s = p_.positive ? (rho[e] > 0 ? rho[e] * rho[e] : 0.0) : rho[e] * rho[e];
                    if (s > topScore) {
                        topScore = s;
                        top = e;
                    }
                }
                if (top == g[j] || topScore <= 0) continue;
                for (int l = 0; l < n; ++l) trial[l] = g[l];
                trial[j] = top;
                moved = consider() || moved;
            }
            if (!p_.bounded) {
                // The Gram matrix is invariant under a common shift, so with the weights fixed
                // the best shift maximises sum_j a_j c_j(d_j + shift).
                double topGain = 0;
                int topShift = 0;
                double base = 0;
                for (int j = 0; j < n; ++j) base += a[j] * correlation_[j * G + g[j]];
                for (int shift = 1; shift < P; ++shift) {
                    double gain = -base;
                    for (int j = 0; j < n; ++j) gain += a[j] * correlation_[j * G + (g[j] + shift) % P];
                    if (gain > topGain) {
                        topGain = gain;
                        topShift = shift;
                    }
                }
                if (topShift != 0) {
                    for (int j = 0; j < n; ++j) trial[j] = (g[j] + topShift) % P;
                    moved = consider() || moved;
                }
            }
            if (!moved) break;
        }
    }

    const Problem& p_;
    const cd* S_;
    int peaks_;
    int n_, K_, G_;
    std::vector<cd> delayed_, trialDelayed_, residual_;
    std::vector<double> correlation_, score_, peakScore_, gridLag_;
    std::vector<cd> product_;
    std::vector<Partial> beam_, next_;
    std::vector<int> order_;
    std::vector<std::uint64_t> keys_;
};

// Step (b) over all rows; a row keeps its old parameters unless the new ones cost less.
// Returns the largest delay change.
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

// Step (a): per bin k, S(k) = argmin sum_i |x_i(k) - sum_j a_ij e^{-i w_k tau_ij} S_j(k)|^2,
// the n x n normal equations accumulated over rows in fixed chunks (same sums for any thread count).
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

// The model is unchanged by s_j(t) -> s_j(t - c) with tau_ij -> tau_ij - c, by scaling s_j
// against a_.j and (without positivity) by a joint sign flip. Each source is centred on the
// middle of the shortest arc holding its delays (so a delay bound stays satisfied), scaled to
// unit RMS, and signed so that its weights sum to >= 0.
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

// One shift-invariant greedy source grown from the residual spectra (rows x bins): the
// shift-aligned average of the rows' residuals (each row aligned to the template by its best
// cross-correlation lag, sign allowed without positivity, weighted by that correlation), refined
// a few times from one template row; every row then fits it by weight and lag and subtracts it
// from its residual. The template is the row with the most residual energy, or (random !=
// nullptr) a row drawn with probability ~ residual energy. Writes source j of `state`; returns
// false when no residual is left.
bool growSource(const Problem& p, std::vector<cd>& residual, SeededRandom* random, int j, State& state) {
    const int K = p.bins, P = p.period, M = p.rows;
    // Template averages use at most ~600 evenly spaced rows; the final fit uses all.
    const int stride = std::max(1, M / 600);
    std::vector<double> corr(static_cast<std::size_t>(P));
    std::vector<cd> product(static_cast<std::size_t>(K)), s(static_cast<std::size_t>(K)), sum(s.size());
    auto bestLag = [&](int i, int& lagOut, double& valueOut) {
        const cd* r = &residual[static_cast<std::size_t>(i) * K];
        for (int k = 0; k < K; ++k) product[k] = std::conj(s[k]) * r[k];
        for (int d = 0; d < P; ++d) corr[d] = 0;
        for (int k = 0; k < K; ++k) {
            const double zr = product[k].real(), zi = product[k].imag();
            const double* cs = &p.cycleCos[static_cast<std::size_t>(k) * P];
            const double* sn = &p.cycleSin[static_cast<std::size_t>(k) * P];
            for (int d = 0; d < P; ++d) corr[d] += zr * cs[d] - zi * sn[d];
        }
        int top = 0;
        double topScore = -std::numeric_limits<double>::infinity();
        for (int d = 0; d < P; ++d) {
            const double score = p.positive ? corr[d] : std::abs(corr[d]);
            if (score > topScore) {
                topScore = score;
                top = d;
            }
        }
        lagOut = top;
        valueOut = corr[top];
    };
    std::vector<double> rowEnergy(static_cast<std::size_t>(M), 0.0);
    double total = 0;
    for (int i = 0; i < M; ++i) {
        for (int k = 0; k < K; ++k) rowEnergy[i] += std::norm(residual[static_cast<std::size_t>(i) * K + k]);
        total += rowEnergy[i];
    }
    int chosen = static_cast<int>(std::max_element(rowEnergy.begin(), rowEnergy.end()) - rowEnergy.begin());
    if (random && total > 0) {
        double u = random->uniform() * total;
        for (int i = 0; i < M; ++i) {
            u -= rowEnergy[i];
            if (u < 0) {
                chosen = i;
                break;
            }
        }
    }
    if (rowEnergy[chosen] <= 0) return false;
    const double norm0 = std::sqrt(rowEnergy[chosen]);
    for (int k = 0; k < K; ++k) s[k] = residual[static_cast<std::size_t>(chosen) * K + k] / norm0;
    for (int round = 0; round < 4; ++round) {
        std::fill(sum.begin(), sum.end(), cd(0, 0));
        for (int i = 0; i < M; i += stride) {
            int d;
            double c;
            bestLag(i, d, c);
            if (p.positive && c <= 0) continue;
            const cd* r = &residual[static_cast<std::size_t>(i) * K];
            for (int k = 0; k < K; ++k) {
                const int m = static_cast<int>((static_cast<long long>(k + 1) * d) % P);
                sum[k] += c * cd(p.unitCos[m], p.unitSin[m]) * r[k];
            }
        }
        double power = 0;
        for (int k = 0; k < K; ++k) power += std::norm(sum[k]);
        if (!(power > 0)) break;
        const double scale = 1.0 / std::sqrt(power);
        for (int k = 0; k < K; ++k) s[k] = sum[k] * scale;
    }
    for (int k = 0; k < K; ++k) state.S[j * K + k] = s[k];
    for (int i = 0; i < M; ++i) {
        int d;
        double c;
        bestLag(i, d, c);
        const double a = p.positive ? std::max(c, 0.0) : c;  // ||s|| = 1
        state.A(i, j) = a;
        state.T(i, j) = wrapDelay(d, P);
        cd* r = &residual[static_cast<std::size_t>(i) * K];
        for (int k = 0; k < K; ++k) {
            const int m = static_cast<int>((static_cast<long long>(k + 1) * d) % P);
            r[k] -= a * cd(p.unitCos[m], -p.unitSin[m]) * s[k];
        }
    }
    return true;
}

// Shift-invariant greedy start: the sources grown one after the other, each from the residual
// the previous ones leave.
State greedyInitialise(const Problem& p, SeededRandom* random) {
    const int n = p.sources, K = p.bins, M = p.rows;
    std::vector<cd> residual = p.spectra;
    State state;
    state.S.assign(static_cast<std::size_t>(n * K), cd(0, 0));
    state.A = Eigen::MatrixXd::Zero(M, n);
    state.T = Eigen::MatrixXd::Zero(M, n);
    for (int j = 0; j < n; ++j)
        if (!growSource(p, residual, random, j, state)) break;
    return state;
}

// Step I of the paper: |x_i(k)|^2 ~ sum_j |a_ij|^2 |S_j(k)|^2 by NMF gives the weights' and
// sources' magnitudes; the source phases come from step (a) at the starting delays (tau = 0 as
// in the paper, or random ones).
State nmfInitialise(const Problem& p, int nmfIterations, SeededRandom& random, bool zeroDelays) {
    const int n = p.sources, K = p.bins;
    Eigen::MatrixXd power(p.rows, K);
    for (int i = 0; i < p.rows; ++i)
        for (int k = 0; k < K; ++k) power(i, k) = std::norm(p.row(i)[k]);
    const NmfResult nmf = nonNegativeFactorisation(power, n, nmfIterations, random.next());
    State state;
    state.A = nmf.W.cwiseSqrt();
    state.T = Eigen::MatrixXd::Zero(p.rows, n);
    if (!zeroDelays)
        for (int i = 0; i < p.rows; ++i)
            for (int j = 0; j < n; ++j) state.T(i, j) = random.uniform(-p.bound, p.bound);
    state.S.assign(static_cast<std::size_t>(n * K), cd(0, 0));
    updateSources(p, state);
    for (int j = 0; j < n; ++j)
        for (int k = 0; k < K; ++k) {
            const double magnitude = std::sqrt(nmf.H(j, k));
            cd& value = state.S[j * K + k];
            const double r = std::abs(value);
            value = r > 0 ? value * (magnitude / r) : cd(magnitude, 0);
        }
    return state;
}

StopReason iterate(const Problem& p, const SeparationOptions& options, int restart, int maxIterations,
                   double reportFloor, State& state, std::vector<IterationRecord>& history, bool& cancelled,
                   bool* plateau = nullptr);
double updateRows(const Problem& p, State& state, const std::vector<char>& search, int peaks);
void updateSources(const Problem& p, State& state);
std::vector<char> rowsForExhaustiveSearch(const Problem& p, const State& state, double factor, double share,
                                          double budget = kExhaustivePassBudget);

// Random smooth sources (harmonic k drawn with amplitude ~ 1/k), every row placed by the global
// delay search: the start of signed fits' odd restarts. From step I, signed fits landed in the
// right basin in none of 96 measured restarts (the power spectra lose the signs that tell
// sources apart); from random sources, in about 1 of 10, as from the greedy start.
State randomSourcesInitialise(const Problem& p, SeededRandom& random) {
    const int n = p.sources, K = p.bins;
    State state;
    state.S.assign(static_cast<std::size_t>(n * K), cd(0, 0));
    for (int j = 0; j < n; ++j)
        for (int k = 0; k < K; ++k) {
            const double amplitude = 1.0 / (1 + k);
            state.S[j * K + k] = cd(amplitude * random.uniform(-1, 1), amplitude * random.uniform(-1, 1));
        }
    state.A = Eigen::MatrixXd::Zero(p.rows, n);
    state.T = Eigen::MatrixXd::Zero(p.rows, n);
    state.rowCost = Eigen::Map<const Eigen::VectorXd>(p.energy.data(), p.rows);
    updateRows(p, state, std::vector<char>(static_cast<std::size_t>(p.rows), 1), p.candidates);
    return state;
}

// Restart r: 0 = greedy from the strongest rows; even r >= 2 = greedy from energy-drawn rows;
// odd r = the paper's step I (tau = 0 at r = 1, random delays after) with positive weights,
// random sources with signed ones.
State initialise(const Problem& p, const SeparationOptions& options, int restart) {
    SeededRandom random(SeededRandom::mix(options.seed + static_cast<std::uint64_t>(restart)));
    State state;
    if (restart == 0)
        state = greedyInitialise(p, nullptr);
    else if (restart % 2 == 0)
        state = greedyInitialise(p, &random);
    else if (!p.positive)
        state = randomSourcesInitialise(p, random);
    else
        state = nmfInitialise(p, options.nmfIterations, random, restart == 1);
    for (int i = 0; i < p.rows; ++i)
        for (int j = 0; j < p.sources; ++j) state.T(i, j) = clampDelay(p, state.T(i, j));
    normalise(p, state);
    computeCosts(p, state);
    return state;
}

struct RestartOutcome {
    int restart = 0;
    State state;
    std::vector<IterationRecord> history;
    StopReason stop = StopReason::IterationLimit;
};

double vafOf(const Problem& p, double cost) { return p.totalVariance > 0 ? 1.0 - cost / p.totalVariance : 1.0; }

// Rows whose residual stands out (relative to its variance, above `factor` x the median row's,
// at most `share` of the rows, the worst first) are likely in a wrong delay basin.
std::vector<char> rowsThatLookStuck(const Problem& p, const State& state, double factor, double share) {
    std::vector<char> flag(static_cast<std::size_t>(p.rows), 0);
    std::vector<double> relative(static_cast<std::size_t>(p.rows));
    for (int i = 0; i < p.rows; ++i) relative[i] = p.energy[i] > 0 ? state.rowCost(i) / p.energy[i] : 0.0;
    std::vector<double> sorted = relative;
    std::nth_element(sorted.begin(), sorted.begin() + p.rows / 2, sorted.end());
    const double threshold = factor * sorted[p.rows / 2] + 1e-20;
    std::vector<std::pair<double, int>> outliers;
    for (int i = 0; i < p.rows; ++i)
        if (relative[i] > threshold) outliers.emplace_back(-relative[i], i);
    std::sort(outliers.begin(), outliers.end());
    const std::size_t cap = static_cast<std::size_t>(std::max(1.0, share * p.rows));
    for (std::size_t r = 0; r < outliers.size() && r < cap; ++r) flag[outliers[r].second] = 1;
    return flag;
}

// The outlier rows (see rowsThatLookStuck) that get the exhaustive search, as many of the worst
// as `budget` (work units, see exhaustivePlan) allows, marked kExhaustiveSearch.
std::vector<char> rowsForExhaustiveSearch(const Problem& p, const State& state, double factor, double share,
                                          double budget) {
    const double work = exhaustivePlan(p).work;
    if (!(work > 0)) return std::vector<char>(static_cast<std::size_t>(p.rows), 0);
    const double affordable = std::max(1.0, std::floor(budget / work));
    std::vector<char> rows = rowsThatLookStuck(p, state, factor, std::min(share, affordable / p.rows));
    for (char& flag : rows) flag = flag ? kExhaustiveSearch : 0;
    return rows;
}

// Which rows get the global delay search this iteration: all in the first two, then in every
// searchInterval-th iteration those above the median relative residual (rows already at the
// common residual level sit in their basin), otherwise only clear outliers (3x, at most 5%).
std::vector<char> rowsToSearch(const Problem& p, const State& state, int iteration, int interval, bool forced) {
    if (iteration <= 2) return std::vector<char>(static_cast<std::size_t>(p.rows), 1);
    if (forced || iteration % interval == 0) return rowsThatLookStuck(p, state, 1.0, 1.0);
    return rowsThatLookStuck(p, state, 3.0, 0.05);
}

// Step II from `state` until convergence or `maxIterations`; appends one record per iteration,
// numbered on from the last record of `history`. `reportFloor` caps the cost the progress
// callback sees (a trial from a worse point reports the best model so far).
// With `plateau` set, it also returns early (IterationLimit, *plateau = true) once the cost has
// fallen by less than kPlateauGain over the last kPlateauWindow iterations: a fit creeping
// through a shallow valley, where a source replacement is worth trying before spending the rest.
StopReason iterate(const Problem& p, const SeparationOptions& options, int restart, int maxIterations,
                   double reportFloor, State& state, std::vector<IterationRecord>& history, bool& cancelled,
                   bool* plateau) {
    if (plateau) *plateau = false;
    const std::size_t start = history.size();
    double cost = state.cost();
    // An exact fit leaves only rounding: ||X||^2 * (a few ulps)^2.
    const double exact = 1e-26 * p.totalVariance;
    const int interval = std::max(1, options.searchInterval);
    const int first = history.empty() ? 0 : history.back().iteration;
    bool forceSearch = false;
    bool wide = false;  // this iteration is the wide search (see below)
    for (int iteration = 1; iteration <= maxIterations; ++iteration) {
        if (cost <= exact) return StopReason::ExactFit;
        const bool searchIteration = iteration <= 2 || iteration % interval == 0 || forceSearch || wide;
        std::vector<char> search;
        if (wide) {
            search = rowsForExhaustiveSearch(p, state, 3.0, 0.05);
            for (char& flag : search) flag = flag ? flag : 1;
        } else {
            search = rowsToSearch(p, state, iteration, interval, forceSearch);
        }
        const double change = updateRows(p, state, search, wide ? std::max(p.candidates, kWidePeaks) : p.candidates);
        // Step (a) is an exact minimiser; the saved state only guards against a ridge-regularised
        // solve on a degenerate bin raising the cost.
        const std::vector<cd> previousS = state.S;
        const Eigen::VectorXd previousRowCost = state.rowCost;
        const double afterRows = state.cost();
        updateSources(p, state);
        computeCosts(p, state);
        if (state.cost() > afterRows) {
            state.S = previousS;
            state.rowCost = previousRowCost;
        }
        normalise(p, state);
        computeCosts(p, state);
        const double previous = cost;
        cost = state.cost();
        history.push_back({first + iteration, cost, vafOf(p, cost), change});
        const double reported = std::min(cost, reportFloor);
        if (options.progress && !options.progress({restart, first + iteration, reported, vafOf(p, reported)})) {
            cancelled = true;
            return StopReason::Cancelled;
        }
        if (cost <= exact) return StopReason::ExactFit;
        // Converged only when an iteration with the global search gained nothing.
        const bool stalled = previous - cost <= options.tolerance * previous;
        // Before stopping, one wide search: every row over more peaks, the outliers over every
        // placement (rows a few peaks miss hold the sources in a wrong basin).
        if (stalled && searchIteration) {
            if (wide) return StopReason::Converged;
            wide = true;
            continue;
        }
        wide = false;
        forceSearch = stalled;
        if (plateau && history.size() >= start + kPlateauWindow &&
            history[history.size() - kPlateauWindow].cost - cost <= kPlateauGain * cost) {
            *plateau = true;
            return StopReason::IterationLimit;
        }
    }
    return StopReason::IterationLimit;
}

// The same model with the sources in `regrow` taken out and grown afresh, one after the other,
// from the residual the others leave.
State replaceSources(const Problem& p, const State& state, const std::vector<int>& regrow) {
    const int n = p.sources, K = p.bins;
    State trial = state;
    for (int j : regrow) trial.A.col(j).setZero();
    std::vector<cd> residual = p.spectra;
    std::vector<cd> delayed(static_cast<std::size_t>(n * K));
    double tau[kMaxSources];
    for (int i = 0; i < p.rows; ++i) {
        for (int l = 0; l < n; ++l) tau[l] = trial.T(i, l);
        delaySources(p, trial.S.data(), tau, n, delayed.data());
        cd* r = &residual[static_cast<std::size_t>(i) * K];
        for (int l = 0; l < n; ++l)
            for (int k = 0; k < K; ++k) r[k] -= trial.A(i, l) * delayed[l * K + k];
    }
    for (int j : regrow) {
        growSource(p, residual, nullptr, j, trial);
        for (int i = 0; i < p.rows; ++i) trial.T(i, j) = clampDelay(p, trial.T(i, j));
    }
    normalise(p, trial);
    computeCosts(p, trial);
    return trial;
}

// How much each source explains: the cost with its weights zeroed, minus the cost.
std::vector<double> sourceContributions(const Problem& p, const State& state) {
    std::vector<double> out(static_cast<std::size_t>(p.sources));
    for (int j = 0; j < p.sources; ++j) {
        State without = state;
        without.A.col(j).setZero();
        computeCosts(p, without);
        out[j] = without.cost() - state.cost();
    }
    return out;
}

RestartOutcome runRestart(const Problem& p, const SeparationOptions& options, int restart, bool& cancelled) {
    RestartOutcome out;
    out.restart = restart;
    out.state = initialise(p, options, restart);
    const double cost = out.state.cost();
    out.history.push_back({0, cost, vafOf(p, cost), 0.0});
    if (options.progress && !options.progress({restart, 0, cost, vafOf(p, cost)})) {
        cancelled = true;
        out.stop = StopReason::Cancelled;
        return out;
    }
    bool plateau = false;
    out.stop = iterate(p, options, restart, options.maxIterations, cost, out.state, out.history, cancelled, &plateau);
    // A converged fit can be a local minimum where two fitted sources share one true source and
    // another true source is spread over all of them (with signed weights especially, where a
    // sign flip plus a shift nearly reproduces a near-sinusoidal source). Source replacement
    // escapes it: the least useful source is grown afresh from the others' residual and the fit
    // rerun; the move is kept only if it ends lower. Each accepted move is one history record.
    // The replacement trials share one budget of options.maxIterations iterations, so a restart
    // costs at most twice its iteration cap.
    int budget = options.maxIterations;
    for (int round = 0; round < kReplacementRounds && budget > 0 && (out.stop == StopReason::Converged || plateau);
         ++round) {
        const std::vector<double> contribution = sourceContributions(p, out.state);
        std::vector<int> order(static_cast<std::size_t>(p.sources));
        for (int j = 0; j < p.sources; ++j) order[j] = j;
        std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return contribution[x] < contribution[y]; });
        bool accepted = false;
        // First keep one source (the most useful first) and regrow all the others, then regrow
        // one source (the least useful first).
        std::vector<std::vector<int>> moves;
        if (p.sources > 2)
            for (auto kept = order.rbegin(); kept != order.rend(); ++kept) {
                std::vector<int> regrow;
                for (int l : order)
                    if (l != *kept) regrow.push_back(l);
                moves.push_back(regrow);
            }
        for (int j : order) moves.push_back({j});
        for (const std::vector<int>& move : moves) {
            const int j = move.front();
            if (budget <= 0) break;
            State trial = replaceSources(p, out.state, move);
            std::vector<IterationRecord> trialHistory{out.history.back()};
            const double best = out.state.cost();
            bool trialPlateau = false;
            const StopReason stop =
                iterate(p, options, restart, budget, best, trial, trialHistory, cancelled, &trialPlateau);
            budget -= static_cast<int>(trialHistory.size()) - 1;
            if (cancelled) {
                out.stop = StopReason::Cancelled;
                return out;
            }
            if (trial.cost() < best * (1 - kReplacementGain)) {
                double change = 0;
                for (const IterationRecord& record : trialHistory) change = std::max(change, record.maxDelayChange);
                IterationRecord record{out.history.back().iteration + 1, trial.cost(), vafOf(p, trial.cost()), change};
                record.replacedSource = j;
                out.history.push_back(record);
                out.state = std::move(trial);
                out.stop = stop;
                plateau = trialPlateau;
                accepted = true;
                break;
            }
        }
        if (!accepted) break;
    }
    // A plateau that no replacement improved: spend the rest of the budget where it is.
    if (plateau) {
        const int used = static_cast<int>(out.history.size()) - 1;
        out.stop = iterate(p, options, restart, std::max(0, options.maxIterations - used), out.state.cost(), out.state,
                           out.history, cancelled);
    }
    return out;
}

// The kept restart's rows that stand out (twice the median relative residual, at most a quarter
// of the rows) try every placement, and if any moved the fit is rerun (at most a quarter of
// maxIterations, within the budget below); repeated while it gains. With the right sources, a few rows in a wrong delay
// basin otherwise stay there. The polish spends at most kPolishShare of the work the restarts
// did (counted in row iterations, so the result does not depend on the machine).
void polishKept(const Problem& p, const SeparationOptions& options, double rowIterations, RestartOutcome& kept,
                bool& cancelled) {
    double budget = kPolishShare * rowIterations * kWorkPerRowIteration;
    const double iterationWork = p.rows * kWorkPerRowIteration;
    while (budget > 0 && !cancelled) {
        const std::vector<char> search = rowsForExhaustiveSearch(p, kept.state, 2.0, 0.25, budget);
        const auto searched = std::count(search.begin(), search.end(), kExhaustiveSearch);
        if (searched == 0) return;
        budget -= static_cast<double>(searched) * exhaustivePlan(p).work;
        State polished = kept.state;
        const double before = polished.cost();
        const double change = updateRows(p, polished, search, std::max(p.candidates, kWidePeaks));
        if (!(polished.cost() < before * (1 - kReplacementGain))) return;
        updateSources(p, polished);
        normalise(p, polished);
        computeCosts(p, polished);
        // The polish pass is one iteration of the history (steps (b) and (a)).
        std::vector<IterationRecord> history = kept.history;
        history.push_back({history.back().iteration + 1, polished.cost(), vafOf(p, polished.cost()), change});
        const double affordable = std::floor(std::max(0.0, budget) / iterationWork);
        const int rerun = static_cast<int>(std::min<double>(options.maxIterations / 4, affordable));
        StopReason stop = kept.stop;
        if (rerun > 0) stop = iterate(p, options, kept.restart, rerun, before, polished, history, cancelled);
        budget -= static_cast<double>(history.size() - kept.history.size() - 1) * iterationWork;
        if (!(polished.cost() < before)) return;
        kept.state = std::move(polished);
        kept.history = std::move(history);
        kept.stop = stop;
    }
}

void validate(const Eigen::MatrixXd& X, const SeparationOptions& options, const char* who) {
    const std::string w = who;
    if (X.rows() < 1 || X.cols() < 3)
        throw std::invalid_argument(w + ": X must have at least 1 row and 3 samples, got " + std::to_string(X.rows()) +
                                    " x " + std::to_string(X.cols()));
    for (Eigen::Index i = 0; i < X.rows(); ++i)
        for (Eigen::Index t = 0; t < X.cols(); ++t)
            if (!std::isfinite(X(i, t)))
                throw std::invalid_argument(w + ": X(" + std::to_string(i) + ", " + std::to_string(t) +
                                            ") is not finite");
    if (options.sources < 1 || options.sources > kMaxSources || options.sources > X.rows())
        throw std::invalid_argument(w + ": sources = " + std::to_string(options.sources) + " must be between 1 and " +
                                    std::to_string(std::min<Eigen::Index>(kMaxSources, X.rows())));
    if (options.restarts < 1) throw std::invalid_argument(w + ": restarts must be >= 1");
    if (options.maxIterations < 0) throw std::invalid_argument(w + ": maxIterations must be >= 0");
    if (options.threads < 1) throw std::invalid_argument(w + ": threads must be >= 1");
    if (options.delayCandidates < 1) throw std::invalid_argument(w + ": delayCandidates must be >= 1");
    if (options.searchInterval < 1) throw std::invalid_argument(w + ": searchInterval must be >= 1");
    if (!(options.tolerance >= 0)) throw std::invalid_argument(w + ": tolerance must be >= 0");
    if (!std::isfinite(options.maxDelay)) throw std::invalid_argument(w + ": maxDelay must be finite");
    if (options.nmfIterations < 0) throw std::invalid_argument(w + ": nmfIterations must be >= 0");
}

// Mean-removed rows, zero-padded to twice their length for non-periodic data.
Eigen::MatrixXd centredRows(const Eigen::MatrixXd& X, const Eigen::VectorXd& means, bool periodic) {
    const Eigen::Index N = X.cols();
    Eigen::MatrixXd centred = Eigen::MatrixXd::Zero(X.rows(), periodic ? N : 2 * N);
    for (Eigen::Index i = 0; i < X.rows(); ++i)
        for (Eigen::Index t = 0; t < N; ++t) centred(i, t) = X(i, t) - means(i);
    return centred;
}

Eigen::VectorXd rowMeansOf(const Eigen::MatrixXd& X) {
    Eigen::VectorXd means(X.rows());
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
        double sum = 0;
        for (Eigen::Index t = 0; t < X.cols(); ++t) sum += X(i, t);
        means(i) = sum / static_cast<double>(X.cols());
    }
    return means;
}

int chooseBandLimit(int requested, int period, const char* who) {
    const int highest = (period - 1) / 2;  // strictly below Nyquist: a delayed Nyquist term is not real
    if (requested < 0 || requested > highest)
        throw std::invalid_argument(std::string(who) + ": bandLimit " + std::to_string(requested) +
                                    " must be between 1 and " + std::to_string(highest) + " (0 = all)");
    return requested == 0 ? highest : requested;
}

SourceSignals toSignals(const Problem& p, const std::vector<cd>& S) {
    SourceSignals out;
    out.period = p.period;
    out.coefficients = Eigen::MatrixXcd::Zero(p.sources, p.bins + 1);
    const double scale = std::sqrt(p.period / 2.0);
    for (int j = 0; j < p.sources; ++j)
        for (int k = 0; k < p.bins; ++k) out.coefficients(j, k + 1) = scale * S[j * p.bins + k];
    return out;
}

// sum of squares of X - Xhat and of X - row means, in a fixed order (portable bits).
double squaredDistance(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Xhat) {
    double sum = 0;
    for (Eigen::Index i = 0; i < X.rows(); ++i)
        for (Eigen::Index t = 0; t < X.cols(); ++t) {
            const double d = X(i, t) - Xhat(i, t);
            sum += d * d;
        }
    return sum;
}

double centredEnergy(const Eigen::MatrixXd& X, const Eigen::VectorXd& means) {
    double sum = 0;
    for (Eigen::Index i = 0; i < X.rows(); ++i)
        for (Eigen::Index t = 0; t < X.cols(); ++t) {
            const double d = X(i, t) - means(i);
            sum += d * d;
        }
    return sum;
}

}  // namespace

const char* stopReasonName(StopReason reason) {
    switch (reason) {
        case StopReason::Converged:
            return "converged";
        case StopReason::IterationLimit:
            return "iteration limit";
        case StopReason::ExactFit:
            return "exact fit";
        case StopReason::Cancelled:
            return "cancelled";
    }
    return "unknown";
}

double SourceSignals::value(int source, double t) const {
    if (source < 0 || source >= count())
        throw std::out_of_range("SourceSignals::value: source " + std::to_string(source) + " is outside 0.." +
                                std::to_string(count() - 1));
    double sum = coefficients(source, 0).real();
    const cd step = unitPhasor(2.0 * kPi * t / period);
    cd phasor = step;
    for (int k = 1; k <= bandLimit(); ++k) {
        sum += 2.0 * (coefficients(source, k) * phasor).real();
        phasor *= step;
    }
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
    if (weights.cols() != n || delays.cols() != n || weights.rows() != delays.rows() ||
        rowMeans.size() != weights.rows())
        throw std::invalid_argument("reconstructRows: weights, delays and row means do not match the sources");
    if (samples < 1 || samples > P || 2 * K >= P)
        throw std::invalid_argument("reconstructRows: samples must be 1.." + std::to_string(P));
    std::vector<double> unitCos(static_cast<std::size_t>(P)), unitSin(unitCos.size());
    for (int m = 0; m < P; ++m) {
        unitCos[m] = portable::portableCos(2.0 * kPi * m / P);
        unitSin[m] = portable::portableSin(2.0 * kPi * m / P);
    }
    std::vector<cd> low(static_cast<std::size_t>(K + 1));
    Eigen::MatrixXd out(weights.rows(), samples);
    for (Eigen::Index i = 0; i < weights.rows(); ++i) {
        std::fill(low.begin(), low.end(), cd(0, 0));
        for (int j = 0; j < n; ++j) {
            const cd step = unitPhasor(-2.0 * kPi * delays(i, j) / P);
            cd phasor(1, 0);
            for (int k = 0; k <= K; ++k) {
                low[k] += weights(i, j) * phasor * sources.coefficients(j, k);
                phasor *= step;
            }
        }
        // x(t) = (1/P) (C_0 + 2 Re sum_k C_k e^{2 pi i k t / P})
        for (int t = 0; t < samples; ++t) {
            double sum = low[0].real();
            int m = 0;
            for (int k = 1; k <= K; ++k) {
                m += t;
                if (m >= P) m %= P;
                sum += 2.0 * (low[k].real() * unitCos[m] - low[k].imag() * unitSin[m]);
            }
            out(i, t) = sum / P + rowMeans(i);
        }
    }
    return out;
}

Eigen::VectorXd vafPerRow(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Xhat) {
    if (X.rows() != Xhat.rows() || X.cols() != Xhat.cols()) throw std::invalid_argument("vafPerRow: shapes differ");
    const Eigen::VectorXd means = rowMeansOf(X);
    Eigen::VectorXd out(X.rows());
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
        const double total = centredEnergy(X.row(i), means.segment(i, 1));
        out(i) = total > 0 ? 1.0 - squaredDistance(X.row(i), Xhat.row(i)) / total : 1.0;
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
        if (labels[i] < 0)
            throw std::invalid_argument("vafByLabel: label of row " + std::to_string(i) + " is negative");
        groups = std::max(groups, labels[i] + 1);
    }
    const Eigen::VectorXd means = rowMeansOf(X);
    std::vector<double> residual(static_cast<std::size_t>(groups), 0.0), total(residual.size(), 0.0);
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
        residual[labels[i]] += squaredDistance(X.row(i), Xhat.row(i));
        total[labels[i]] += centredEnergy(X.row(i), means.segment(i, 1));
    }
    std::vector<double> out(residual.size());
    for (std::size_t g = 0; g < out.size(); ++g) out[g] = total[g] > 0 ? 1.0 - residual[g] / total[g] : 1.0;
    return out;
}

SeparationResult separate(const Eigen::MatrixXd& X, const SeparationOptions& options) {
    validate(X, options, "separate");
    const int N = static_cast<int>(X.cols());
    SeparationResult result;
    result.rowMeans = rowMeansOf(X);
    const Eigen::MatrixXd centred = centredRows(X, result.rowMeans, options.periodic);
    const int period = static_cast<int>(centred.cols());
    const Problem problem = makeProblem(centred, chooseBandLimit(options.bandLimit, period, "separate"), options);

    bool cancelled = false;
    double rowIterations = 0;  // work of the restarts, for the polish's budget
    RestartOutcome best;
    for (int restart = 0; restart < options.restarts && !cancelled; ++restart) {
        RestartOutcome outcome = runRestart(problem, options, restart, cancelled);
        rowIterations += static_cast<double>(outcome.history.size()) * problem.rows;
        const double cost = outcome.state.cost();
        result.restartCosts.push_back(cost);
        if (restart == 0 || cost < best.state.cost()) {
            best = std::move(outcome);
            result.restartUsed = restart;
        }
    }
    if (!cancelled) {
        polishKept(problem, options, rowIterations, best, cancelled);
        result.restartCosts[result.restartUsed] = best.state.cost();
    }
    result.sources = toSignals(problem, best.state.S);
    result.weights = best.state.A;
    result.delays = best.state.T;
    result.history = best.history;
    result.stopReason = cancelled ? StopReason::Cancelled : best.stop;
    result.bandLimit = problem.bins;
    result.period = period;
    result.reconstruction = reconstructRows(result.sources, result.weights, result.delays, result.rowMeans, N);
    result.cost = squaredDistance(X, result.reconstruction);
    result.vafPerRow = vafPerRow(X, result.reconstruction);
    const double total = centredEnergy(X, result.rowMeans);
    result.vaf = total > 0 ? 1.0 - result.cost / total : 1.0;
    return result;
}

RowFit fitRowsToSources(const Eigen::MatrixXd& X, const SourceSignals& sources, const SeparationOptions& options) {
    SeparationOptions rowOptions = options;
    rowOptions.sources = sources.count();
    validate(X, rowOptions, "fitRowsToSources");
    // One pass over fixed sources, not one of many iterations: search more peaks per source.
    rowOptions.delayCandidates = std::max(options.delayCandidates, 8);
    const int N = static_cast<int>(X.cols());
    const int period = options.periodic ? N : 2 * N;
    if (sources.period != period)
        throw std::invalid_argument("fitRowsToSources: the sources have period " + std::to_string(sources.period) +
                                    ", the rows need " + std::to_string(period) +
                                    (options.periodic ? " (periodic)" : " (zero-padded)"));
    RowFit fit;
    fit.rowMeans = rowMeansOf(X);
    const Problem problem =
        makeProblem(centredRows(X, fit.rowMeans, options.periodic), sources.bandLimit(), rowOptions);
    State state;
    state.S.resize(static_cast<std::size_t>(problem.sources * problem.bins));
    const double scale = std::sqrt(2.0 / period);
    for (int j = 0; j < problem.sources; ++j)
        for (int k = 0; k < problem.bins; ++k) state.S[j * problem.bins + k] = scale * sources.coefficients(j, k + 1);
    state.A = Eigen::MatrixXd::Zero(problem.rows, problem.sources);
    state.T = Eigen::MatrixXd::Zero(problem.rows, problem.sources);
    state.rowCost = Eigen::Map<const Eigen::VectorXd>(problem.energy.data(), problem.rows);  // zero weights
    // Two passes of the global row search: the first finds the basin, the second polishes.
    const std::vector<char> everyRow(static_cast<std::size_t>(problem.rows), 1);
    // Then the rows that still stand out try every placement.
    for (int pass = 0; pass < 2; ++pass) updateRows(problem, state, everyRow, problem.candidates);
    updateRows(problem, state, rowsForExhaustiveSearch(problem, state, 3.0, 0.05), problem.candidates);
    fit.weights = state.A;
    fit.delays = state.T;
    fit.reconstruction = reconstructRows(sources, fit.weights, fit.delays, fit.rowMeans, N);
    fit.vafPerRow = vafPerRow(X, fit.reconstruction);
    const double total = centredEnergy(X, fit.rowMeans);
    fit.vaf = total > 0 ? 1.0 - squaredDistance(X, fit.reconstruction) / total : 1.0;
    return fit;
}

}  // namespace anechoic
