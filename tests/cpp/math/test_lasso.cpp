// The one-hot lasso solvers against an independent brute-force minimiser of the same objective
// (proximal gradient on the raw observations), the optimality (KKT) conditions, and gammaMax.
#include "lasso.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace anechoic;

namespace {

// Reproducible uniform/normal draws from raw 64-bit values (the std distributions are
// implementation-defined).
struct Draws {
    std::mt19937_64 engine;
    explicit Draws(std::uint64_t seed) : engine(seed) {}
    double uniform() { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }
    double normal() { return std::sqrt(-2 * std::log(1 - uniform())) * std::cos(6.283185307179586 * uniform()); }
};

struct Observations {
    std::vector<int> group, style;
    std::vector<double> y;
    int groups = 1, styles = 1;
    OneHotCells cells() const {
        OneHotCells c{Eigen::MatrixXd::Zero(groups, styles), Eigen::MatrixXd::Zero(groups, styles)};
        for (std::size_t r = 0; r < y.size(); ++r) {
            c.count(group[r], style[r]) += 1;
            c.sum(group[r], style[r]) += y[r];
        }
        return c;
    }
};

// counts[g][k] observations per cell, y = mu_g + c_k + noise.
Observations makeObservations(const std::vector<std::vector<int>>& counts, const std::vector<double>& mu,
                              const std::vector<double>& c, double noise, std::uint64_t seed) {
    Draws draws(seed);
    Observations o;
    o.groups = static_cast<int>(counts.size());
    o.styles = static_cast<int>(counts[0].size());
    for (int g = 0; g < o.groups; ++g)
        for (int k = 0; k < o.styles; ++k)
            for (int i = 0; i < counts[g][k]; ++i) {
                o.group.push_back(g);
                o.style.push_back(k);
                o.y.push_back(mu[g] + c[k] + noise * draws.normal());
            }
    return o;
}

double objective(const Observations& o, double gamma, const Eigen::VectorXd& mu, const Eigen::VectorXd& c) {
    double e = 0;
    for (std::size_t r = 0; r < o.y.size(); ++r) {
        const double d = o.y[r] - mu[o.group[r]] - c[o.style[r]];
        e += d * d;
    }
    for (int k = 1; k < c.size(); ++k) e += gamma * std::abs(c[k]);
    return e;
}

// Brute force: proximal gradient (ISTA) over every observation, many iterations.
double bruteForceMinimum(const Observations& o, double gamma) {
    Eigen::VectorXd mu = Eigen::VectorXd::Zero(o.groups), c = Eigen::VectorXd::Zero(o.styles);
    const double step = 1.0 / (4.0 * static_cast<double>(o.y.size()));  // 1 / Lipschitz bound of the gradient
    for (int iteration = 0; iteration < 200000; ++iteration) {
        Eigen::VectorXd gMu = Eigen::VectorXd::Zero(o.groups), gC = Eigen::VectorXd::Zero(o.styles);
        for (std::size_t r = 0; r < o.y.size(); ++r) {
            const double d = -2 * (o.y[r] - mu[o.group[r]] - c[o.style[r]]);
            gMu[o.group[r]] += d;
            gC[o.style[r]] += d;
        }
        mu -= step * gMu;
        for (int k = 1; k < o.styles; ++k) c[k] = softThreshold(c[k] - step * gC[k], step * gamma);
    }
    return objective(o, gamma, mu, c);
}

}  // namespace

TEST(Lasso, SoftThreshold) {
    EXPECT_EQ(softThreshold(3.0, 1.0), 2.0);
    EXPECT_EQ(softThreshold(-3.0, 1.0), -2.0);
    EXPECT_EQ(softThreshold(0.5, 1.0), 0.0);
    EXPECT_EQ(softThreshold(-1.0, 1.0), 0.0);
}

TEST(Lasso, ClosedFormEqualsBruteForceOnUnbalancedDesigns) {
    // Neutral 5 trials; styles of 1, 8 and 3 trials with effects of both signs and one zero.
    const Observations o = makeObservations({{5, 1, 8, 3}}, {1.0}, {0.0, 0.8, -0.5, 0.0}, 0.2, 11);
    const OneHotCells cells = o.cells();
    const double gmax = gammaMax(cells);
    for (double fraction : {0.0, 0.02, 0.1, 0.3, 0.6, 0.9, 1.0, 1.5}) {
        const double gamma = fraction * gmax;
        const OneHotLassoSolution x = solveSingleGroup(cells, gamma);
        EXPECT_LT(kktViolation(cells, gamma, x), 1e-10 * gmax) << "gamma " << gamma;
        const double best = objective(o, gamma, x.intercepts, x.effects);
        EXPECT_NEAR(best, bruteForceMinimum(o, gamma), 1e-9 * best) << "gamma " << gamma;
        // No nearby point is better (convexity makes this a global statement).
        Draws draws(static_cast<std::uint64_t>(fraction * 1000) + 1);
        for (int trial = 0; trial < 200; ++trial) {
            Eigen::VectorXd mu = x.intercepts, c = x.effects;
            mu[0] += 1e-3 * draws.normal();
            for (int k = 1; k < c.size(); ++k) c[k] += 1e-3 * draws.normal();
            EXPECT_GE(objective(o, gamma, mu, c), best - 1e-12);
        }
    }
}

TEST(Lasso, ClosedFormWithoutReferenceObservationsStillMinimises) {
    // A leave-one-out fold may hold no neutral trial: a_0 is then set by the shrunk styles only.
    const Observations o = makeObservations({{0, 4, 2, 6}}, {1.0}, {0.0, 0.3, -0.4, 0.05}, 0.1, 12);
    const OneHotCells cells = o.cells();
    for (double gamma : {0.05, 0.4, 1.0, 3.0}) {
        const OneHotLassoSolution x = solveSingleGroup(cells, gamma);
        EXPECT_LT(kktViolation(cells, gamma, x), 1e-10);
        const double best = objective(o, gamma, x.intercepts, x.effects);
        EXPECT_NEAR(best, bruteForceMinimum(o, gamma), 1e-8 * best) << "gamma " << gamma;
    }
}

TEST(Lasso, GammaZeroGivesMeanDifferencesAndNeutralMean) {
    const Observations o = makeObservations({{4, 3, 6}}, {2.0}, {0.0, 1.0, -1.0}, 0.3, 13);
    const OneHotCells cells = o.cells();
    const OneHotLassoSolution x = solveSingleGroup(cells, 0.0);
    const double m0 = cells.sum(0, 0) / 4, m1 = cells.sum(0, 1) / 3, m2 = cells.sum(0, 2) / 6;
    EXPECT_NEAR(x.intercepts[0], m0, 1e-14);
    EXPECT_NEAR(x.effects[1], m1 - m0, 1e-14);
    EXPECT_NEAR(x.effects[2], m2 - m0, 1e-14);
}

TEST(Lasso, GammaMaxIsExactlyWhereAllEffectsVanish) {
    const Observations o = makeObservations({{6, 2, 9, 4}}, {0.5}, {0.0, 0.7, 0.2, -0.3}, 0.1, 14);
    const OneHotCells cells = o.cells();
    const double gmax = gammaMax(cells);
    ASSERT_GT(gmax, 0);
    const OneHotLassoSolution at = solveSingleGroup(cells, gmax);
    EXPECT_TRUE((at.effects.array() == 0).all());
    EXPECT_NEAR(at.intercepts[0], std::accumulate(o.y.begin(), o.y.end(), 0.0) / o.y.size(), 1e-12);  // pooled mean
    EXPECT_TRUE((solveSingleGroup(cells, 2 * gmax).effects.array() == 0).all());
    EXPECT_GT((solveSingleGroup(cells, 0.999 * gmax).effects.array() != 0).count(), 0);
    const OneHotLassoSolution descent = solveByCoordinateDescent(cells, gmax, {}, {});
    EXPECT_TRUE((descent.effects.array() == 0).all());
}

TEST(Lasso, CoordinateDescentWithOneGroupEqualsTheClosedForm) {
    const Observations o = makeObservations({{5, 1, 8, 3}}, {1.0}, {0.0, 0.8, -0.5, 0.0}, 0.2, 15);
    const OneHotCells cells = o.cells();
    for (double fraction : {0.0, 0.05, 0.3, 0.8}) {
        const double gamma = fraction * gammaMax(cells);
        const OneHotLassoSolution closed = solveSingleGroup(cells, gamma);
        const OneHotLassoSolution descent = solveByCoordinateDescent(cells, gamma, {}, {});
        EXPECT_TRUE(descent.converged);
        EXPECT_NEAR(descent.intercepts[0], closed.intercepts[0], 1e-9);
        for (int k = 1; k < 4; ++k) {
            EXPECT_NEAR(descent.effects[k], closed.effects[k], 1e-9);
            EXPECT_EQ(descent.effects[k] == 0, closed.effects[k] == 0) << "zero pattern differs at style " << k;
        }
    }
}

TEST(Lasso, CoordinateDescentWithGroupsMeetsKktAndBruteForce) {
    // Three actors, unbalanced and incomplete cells (actor 2 never walks style 3).
    const Observations o =
        makeObservations({{3, 2, 1, 2}, {1, 3, 2, 1}, {2, 1, 4, 0}}, {1.0, 1.4, 0.7}, {0.0, 0.6, -0.4, 0.0}, 0.1, 16);
    const OneHotCells cells = o.cells();
    const double gmax = gammaMax(cells);
    for (double fraction : {0.01, 0.2, 0.5}) {
        const double gamma = fraction * gmax;
        const OneHotLassoSolution x = solveByCoordinateDescent(cells, gamma, {}, {});
        EXPECT_TRUE(x.converged);
        EXPECT_LT(kktViolation(cells, gamma, x), 1e-8 * gmax);
        const double best = objective(o, gamma, x.intercepts, x.effects);
        EXPECT_NEAR(best, bruteForceMinimum(o, gamma), 1e-8 * best);
    }
}

TEST(Lasso, IterationCapIsReported) {
    const Observations o = makeObservations({{3, 2, 1}, {1, 3, 2}}, {1.0, 1.4}, {0.0, 0.6, -0.4}, 0.1, 17);
    const OneHotLassoSolution x = solveByCoordinateDescent(o.cells(), 0.01, {1e-15, 1}, {});
    EXPECT_FALSE(x.converged);
    EXPECT_EQ(x.sweeps, 1);
}

TEST(Lasso, EmptyGroupGetsTheWeightedMeanIntercept) {
    OneHotCells cells{Eigen::MatrixXd::Zero(3, 2), Eigen::MatrixXd::Zero(3, 2)};
    cells.count << 2, 1, 0, 0, 1, 1;
    cells.sum << 2.0, 1.5, 0, 0, 3.0, 3.5;
    const OneHotLassoSolution x = solveByCoordinateDescent(cells, 0.1, {}, {});
    EXPECT_NEAR(x.intercepts[1], (3 * x.intercepts[0] + 2 * x.intercepts[2]) / 5, 1e-12);
}

TEST(Lasso, BadInputIsRefused) {
    OneHotCells cells{Eigen::MatrixXd::Ones(1, 2), Eigen::MatrixXd::Ones(1, 2)};
    EXPECT_THROW(solveSingleGroup(cells, -1.0), std::invalid_argument);
    EXPECT_THROW(solveSingleGroup(cells, std::nan("")), std::invalid_argument);
    OneHotCells two{Eigen::MatrixXd::Ones(2, 2), Eigen::MatrixXd::Ones(2, 2)};
    EXPECT_THROW(solveSingleGroup(two, 1.0), std::invalid_argument);
    OneHotCells mismatched{Eigen::MatrixXd::Ones(1, 2), Eigen::MatrixXd::Ones(1, 3)};
    EXPECT_THROW(gammaMax(mismatched), std::invalid_argument);
}

TEST(Lasso, SupportNeedNotBeMonotoneInGammaForVeryUnbalancedDesigns) {
    // One neutral trial, a large style (20 trials) barely different from it, three single-trial
    // styles far above: shrinking those pulls a_0 up by about gamma, so the large style's effect
    // is 0 at gamma = 0.01 yet clearly non-zero at gamma = 0.1 (documented in emotion-model.md).
    OneHotCells cells{Eigen::MatrixXd(1, 5), Eigen::MatrixXd(1, 5)};
    cells.count << 1, 20, 1, 1, 1;
    cells.sum << 0, 20 * 0.01, 5, 5, 5;
    EXPECT_EQ(solveSingleGroup(cells, 0.01).effects[1], 0.0);
    EXPECT_LT(solveSingleGroup(cells, 0.1).effects[1], -0.05);
    EXPECT_LT(kktViolation(cells, 0.1, solveSingleGroup(cells, 0.1)), 1e-12);
}
