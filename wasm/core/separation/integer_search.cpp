// The row search's global part: integer delays from the cross-correlation of each source with
// the row (beam search over the strongest peaks, with signed weights also exhaustive
// placements), polished by coordinate moves and a common shift, then refined continuously.
#include "detail/row_search.hpp"
#include "detail/steps.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace anechoic::detail {

namespace {
constexpr int kKeptConfigs = 3;  // integer configurations polished and refined per row search
}  // namespace

// rho(e) = c_j(e) - sum_{l in use, a_l != 0} a_l <s_j(. - e), s_l(. - g_l)> over the grid: the
// correlation of source j with the row's residual after the other placed sources. One
// contiguous pass per placed source (the lags of a fixed g_l are consecutive in gridLag_),
// subtracting in source order as a per-element loop would.
void RowSearch::residualCorrelation(int j, const bool* use, const double* a, const int* g, double* rho) const {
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

double RowSearch::integerCost(int i, const int* g, double* w) const {
    double G[kMaxSources * kMaxSources], b[kMaxSources];
    for (int j = 0; j < n_; ++j) {
        b[j] = correlation_[j * G_ + g[j]];
        for (int l = 0; l < n_; ++l) G[j * n_ + l] = lag(j, l, g[j], g[l]);
    }
    return p_.energy[i] + solveWeights(p_, n_, G, b, w);
}

// Appends the `want` highest local maxima of the score (c for positive weights, |c| else).
// Plain arrays: a std::pair array was zero-filled on every call (8 % of this function's time).
void RowSearch::topPeaks(const double* c, int want, int* out, int& count) {
    const int G = G_;
    double topScore[kMaxSmallSolve];
    int topIndex[kMaxSmallSolve];
    int found = 0;
    const double* score = c;
    if (!p_.positive) {
        double* magnitude = peakScore_.data();
        for (int g = 0; g < G; ++g) magnitude[g] = std::abs(c[g]);
        score = magnitude;
    }
    for (int g = 0; g < G; ++g) {
        const double s = score[g];
        const double left = g > 0 ? score[g - 1] : (p_.bounded ? -1.0 : score[G - 1]);
        const double right = g + 1 < G ? score[g + 1] : (p_.bounded ? -1.0 : score[0]);
        if (!(s >= left && s > right) || s <= 0) continue;
        if (found < want) {
            ++found;
        } else if (!(s > topScore[found - 1])) {
            continue;
        }
        topScore[found - 1] = s;
        topIndex[found - 1] = g;
        for (int q = found - 1; q > 0 && topScore[q] > topScore[q - 1]; --q) {
            std::swap(topScore[q], topScore[q - 1]);
            std::swap(topIndex[q], topIndex[q - 1]);
        }
    }
    for (int q = 0; q < found; ++q) {
        bool duplicate = false;
        for (int e = 0; e < count; ++e) duplicate = duplicate || out[e] == topIndex[q];
        if (!duplicate) out[count++] = topIndex[q];
    }
}

// Beam search over integer delays (matching pursuit with backtracking): sources are placed
// one at a time, every partial placement extended by the strongest peaks of each free
// source's correlation with the residual of the placed ones, scored with all placed weights
// refitted; the best few survive each level. Sequential placement finds a weak source that
// the raw correlation hides under a strong one; the beam keeps a half-cycle shift with a sign
// flip, or two sources swapping roles, alive instead of deciding greedily.
template <typename Offer>
void RowSearch::beamSearch(int i, const Offer& offer) {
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
        // An open-addressing table of the children's keys (index into next_, -1 empty), at most
        // half full: the linear scan it replaces was a fifth of search()'s own time at n = 8.
        std::size_t slots = 16;
        while (slots < 2 * beam_.size() * static_cast<std::size_t>(n * std::max(peaks, 1))) slots <<= 1;
        slots_.assign(slots, -1);
        const std::size_t mask = slots - 1;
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
                    std::size_t slot = (key ^ (key >> 32)) & mask;
                    bool seen = false;
                    while (slots_[slot] >= 0) {
                        const auto q = static_cast<std::size_t>(slots_[slot]);
                        if (keys_[q] == key && samePlacement(next_[q], child)) {
                            seen = true;
                            break;
                        }
                        slot = (slot + 1) & mask;
                    }
                    if (seen) continue;
                    child.cost = subsetCost(i, child);
                    slots_[slot] = static_cast<int>(next_.size());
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
void RowSearch::exhaustiveSearch(int i, const int* base, const Offer& offer) {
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

std::uint64_t RowSearch::placementKey(const Partial& partial) const {
    std::uint64_t key = 1469598103934665603ull;
    for (int j = 0; j < n_; ++j)
        key = (key ^ static_cast<std::uint64_t>(partial.use[j] ? partial.g[j] + 1 : 0)) * 1099511628211ull;
    return key;
}

bool RowSearch::samePlacement(const Partial& x, const Partial& y) const {
    for (int j = 0; j < n_; ++j)
        if (x.use[j] != y.use[j] || (x.use[j] && x.g[j] != y.g[j])) return false;
    return true;
}

// Cost with only the placed sources (the others' weights zero); fills partial.a.
double RowSearch::subsetCost(int i, Partial& partial) const {
    int index[kMaxSources];
    int m = 0;
    for (int j = 0; j < n_; ++j)
        if (partial.use[j]) index[m++] = j;
    double G[kMaxSources * kMaxSources], b[kMaxSources], w[kMaxSources];
    for (int u = 0; u < m; ++u) {
        b[u] = correlation_[index[u] * G_ + partial.g[index[u]]];
        for (int v = 0; v < m; ++v) G[u * m + v] = lag(index[u], index[v], partial.g[index[u]], partial.g[index[v]]);
    }
    const double objective = solveWeights(p_, m, G, b, w);
    for (int j = 0; j < n_; ++j) partial.a[j] = 0;
    for (int u = 0; u < m; ++u) partial.a[index[u]] = w[u];
    return p_.energy[i] + objective;
}

// Coordinate moves: each delay over the whole grid scored on the correlation with the
// residual of the other sources (the exact gain with only its own weight refitted), the
// winner checked with all weights refitted; then the whole row shifted together.
void RowSearch::polish(int i, int* g, double* a, double& cost) {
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

double RowSearch::search(int i, double* tau, double* a, double cost, bool exhaustive) {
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
    int current[kMaxSources] = {};  // entries n.. unused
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

}  // namespace anechoic::detail
