// Step (b) for one row, with its scratch space: the row's weights and delays that minimise
// ||x_i - sum_j a_ij s_j(. - tau_ij)||^2 given the sources. Two searches: the continuous one
// (Gauss-Newton on the delays, weights re-solved exactly; row_search.cpp) and the global one
// over integer delays (beam search on cross-correlation tables, exhaustive placements,
// coordinate moves; integer_search.cpp).
#pragma once

#include "detail/problem.hpp"

#include <cstdint>
#include <vector>

namespace anechoic::detail {

class RowSearch {
public:
    // `lag`: the lag tables of makeLagTable (empty when only costAt is used); `peaks`:
    // correlation peaks per source the integer search tries.
    RowSearch(const Problem& p, const std::vector<cd>& S, const std::vector<double>& lag, int peaks);

    // Exact cost of the weights a at the delays tau.
    double costAt(int i, const double* tau, const double* a);

    // Optimal weights at the delays tau; returns the exact cost.
    double solve(int i, const double* tau, double* a);

    // Optimal weights at the delays tau; returns the exact cost. Fills `delayed`.
    double solveAt(int i, const double* tau, double* a, cd* delayed);

    // Gauss-Newton (Levenberg-damped) on the continuous delays, the weights re-solved exactly
    // after every step (variable projection); a step is taken only if it lowers the cost.
    // `fresh`: the last solveAt was for (tau, a) into delayed_, so delayed_ and residual_ hold them.
    double refine(int i, double* tau, double* a, double cost, int maxSteps, bool fresh);

    // Global search over integer delays: the strongest peaks of each source's cross-correlation
    // with the row combined jointly (every weight refitted), the best few configurations
    // polished by coordinate moves over the whole grid and by a common shift of the row, then
    // refined continuously. Returns the best cost found; tau, a hold its parameters.
    double search(int i, double* tau, double* a, double cost, bool exhaustive);

private:
    // A partial placement of the beam search: the delays of the placed sources (use) and their
    // refitted weights.
    struct Partial {
        int g[kMaxSources];
        bool use[kMaxSources];
        double a[kMaxSources];
        double cost;
    };

    double residualCost(int i, const double* a, const cd* delayed);
    int toGridIndex(double tau) const;

    // <s_j(. - d_j), s_l(. - d_l)> for grid indices gj, gl (the grid is consecutive integers).
    double lag(int j, int l, int gj, int gl) const { return gridLag_[(j * n_ + l) * (2 * G_ - 1) + gj - gl + G_ - 1]; }

    void residualCorrelation(int j, const bool* use, const double* a, const int* g, double* rho) const;
    double integerCost(int i, const int* g, double* w) const;
    void topPeaks(const double* c, int want, int* out, int& count);
    template <typename Offer>
    void beamSearch(int i, const Offer& offer);
    template <typename Offer>
    void exhaustiveSearch(int i, const int* base, const Offer& offer);
    std::uint64_t placementKey(const Partial& partial) const;
    bool samePlacement(const Partial& x, const Partial& y) const;
    double subsetCost(int i, Partial& partial) const;
    void polish(int i, int* g, double* a, double& cost);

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
    std::vector<int> slots_;  // the beam level's hash table of keys_
};

}  // namespace anechoic::detail
