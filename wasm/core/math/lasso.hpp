// Exact L1-penalised least squares for one-hot designs (the emotion model's Eq. 9, per feature).
//
// Observations y_r fall into cells (group g(r), style s(r)); style 0 is the reference (neutral)
// whose effect is fixed at 0. The problem for one response feature is
//
//     minimise  sum_r (y_r - mu_g(r) - c_s(r))^2 + gamma * sum_{k>=1} |c_k|
//
// with unpenalised group intercepts mu_g (one group: the neutral mean a_0; several: a_0 plus
// actor offsets). It depends on the data only through the cell counts n_gk and sums S_gk, which
// is what makes leave-one-out cheap (subtract one observation from its cell).
//
// One group: closed form (see solveSingleGroup). Several groups: exact block coordinate descent
// (all c_k by soft-thresholding given mu, all mu_g by cell means given c, and an exact line
// minimisation along the common shift mu + d, c - d that the first two blocks resolve slowly),
// run to convergence. Both are exact minimisers; no sub-gradient steps anywhere.
#pragma once

#include <Eigen/Core>

namespace anechoic {

// Cell statistics of one response: groups x styles, column 0 the reference style.
struct OneHotCells {
    Eigen::MatrixXd count;
    Eigen::MatrixXd sum;
    int groups() const { return static_cast<int>(count.rows()); }
    int styles() const { return static_cast<int>(count.cols()); }
};

struct OneHotLassoSolution {
    // mu_g per group. A group without observations gets the count-weighted mean of the others
    // (its offset from a_0 is then 0), so predictions for it stay defined.
    Eigen::VectorXd intercepts;
    Eigen::VectorXd effects;  // c_k per style; effects[0] = 0 (reference)
    int sweeps = 0;           // coordinate-descent sweeps (0 for the closed form)
    bool converged = true;
};

struct CoordinateDescentOptions {
    // Stop when no coefficient moved by more than tolerance * scale in a sweep, scale being the
    // largest |cell mean - overall mean| (the data's own spread of cell means).
    double tolerance = 1e-12;
    int maxSweeps = 20000;
};

// soft(z, t) = sign(z) max(|z| - t, 0).
double softThreshold(double z, double threshold);

// One group, exact closed form. With n_k trials and mean m_k per style, for a fixed a_0 each
// c_k = soft(m_k - a_0, gamma / (2 n_k)); substituting gives a convex profile in a_0 whose
// derivative is 2 h(a_0),
//     h(x) = n_0 (x - m_0) + sum_k clip(n_k (x - m_k), -gamma/2, gamma/2),
// non-decreasing and piecewise linear with breakpoints m_k +- gamma / (2 n_k): its root is found
// exactly by evaluating h at the sorted breakpoints and interpolating on the bracketing segment.
// So a_0 is the neutral mean only when every style is active; a style whose effect is shrunk
// to 0 pools its trials into a_0. Without reference observations (possible in a leave-one-out
// fold) the root may be an interval: its midpoint is taken. cells must have one row.
OneHotLassoSolution solveSingleGroup(const OneHotCells& cells, double gamma);

// Any number of groups: exact block coordinate descent from `start` (warm start; pass an empty
// solution for a cold start from c = 0).
OneHotLassoSolution solveByCoordinateDescent(const OneHotCells& cells, double gamma,
                                             const CoordinateDescentOptions& options, const OneHotLassoSolution& start);

// The smallest gamma for which every c_k is 0: with c = 0 the intercepts are the group means,
// and c_k = 0 stays optimal while |2 (S_.k - sum_g n_gk mu_g)| <= gamma.
double gammaMax(const OneHotCells& cells);

// Largest violation of the optimality (KKT) conditions, in units of the objective's gradient:
// |dE/dmu_g| = 0, and for each style |dE/dc_k + gamma sign(c_k)| = 0 when c_k != 0 or
// |dE/dc_k| <= gamma when c_k = 0.
double kktViolation(const OneHotCells& cells, double gamma, const OneHotLassoSolution& solution);

}  // namespace anechoic
