// The anechoic demixing engine against ground truth (data made exactly from the model) and its
// invariants. Noise levels are the noise standard deviation relative to the clean data's RMS.
#include "anechoic_synthetic.hpp"
#include "fourier.hpp"
#include "pca.hpp"
#include "seeded_random.hpp"
#include "separation.hpp"
#include "separation_recovery.hpp"
#include "small_solve.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace anechoic;
using anechoic::testing::blindFit;
using anechoic::testing::circularDifference;
using anechoic::testing::compare;
using anechoic::testing::groundTruth;

TEST(SeparationParts, NonNegativeLeastSquaresMatchesBruteForce) {
    SeededRandom random(3);
    for (int trial = 0; trial < 50; ++trial) {
        const int n = 1 + trial % 5;
        double A[8 * 5], y[8];
        for (int r = 0; r < 8; ++r)
            for (int c = 0; c < n; ++c) A[r * n + c] = random.normal();
        for (int r = 0; r < 8; ++r) y[r] = random.normal();
        double G[25], b[5], x[5];
        for (int u = 0; u < n; ++u) {
            b[u] = 0;
            for (int r = 0; r < 8; ++r) b[u] += A[r * n + u] * y[r];
            for (int v = 0; v < n; ++v) {
                G[u * n + v] = 0;
                for (int r = 0; r < 8; ++r) G[u * n + v] += A[r * n + u] * A[r * n + v];
            }
        }
        const double objective = smallNonNegativeLeastSquares(n, G, b, x);
        for (int u = 0; u < n; ++u) EXPECT_GE(x[u], 0.0);
        EXPECT_NEAR(objective, smallObjective(n, G, b, x), 1e-12);
        // Brute force: the best unconstrained solution over every support that is feasible.
        double best = 0;  // x = 0
        for (int mask = 1; mask < (1 << n); ++mask) {
            int idx[5], m = 0;
            for (int c = 0; c < n; ++c)
                if (mask & (1 << c)) idx[m++] = c;
            double g[25], h[5], z[5];
            for (int u = 0; u < m; ++u) {
                h[u] = b[idx[u]];
                for (int v = 0; v < m; ++v) g[u * m + v] = G[idx[u] * n + idx[v]];
            }
            const double value = smallLeastSquares(m, g, h, z);
            bool feasible = true;
            for (int u = 0; u < m; ++u) feasible = feasible && z[u] >= 0;
            if (feasible) best = std::min(best, value);
        }
        EXPECT_NEAR(objective, best, 1e-10) << "trial " << trial;
    }
}

// Least squares against the normal-equation solution; a singular Gram still gives a finite minimiser.
TEST(SeparationParts, SmallLeastSquaresAndHermitianSolve) {
    const double G[9] = {4, 1, 0, 1, 3, 1, 0, 1, 2}, b[3] = {1, 2, 3};
    double x[3];
    smallLeastSquares(3, G, b, x);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(G[3 * i] * x[0] + G[3 * i + 1] * x[1] + G[3 * i + 2] * x[2], b[i], 1e-13);
    const double singular[4] = {1, 1, 1, 1}, rhs[2] = {2, 2};
    double y[2];
    const double value = smallLeastSquares(2, singular, rhs, y);
    EXPECT_NEAR(y[0] + y[1], 2.0, 1e-5);
    EXPECT_NEAR(value, -4.0, 1e-5);
    using cd = std::complex<double>;
    const cd N[4] = {cd(2, 0), cd(0.5, 0.5), cd(0.5, -0.5), cd(3, 0)}, r[2] = {cd(1, 2), cd(-1, 0.5)};
    cd s[2];
    smallHermitianSolve(2, N, r, s);
    EXPECT_LT(std::abs(N[0] * s[0] + N[1] * s[1] - r[0]), 1e-13);
    EXPECT_LT(std::abs(N[2] * s[0] + N[3] * s[1] - r[1]), 1e-13);
}

TEST(SeparationParts, FourierPlanMatchesRealFft) {
    std::vector<double> signal(100);
    for (int t = 0; t < 100; ++t) signal[t] = std::sin(0.3 * t) + 0.1 * t;
    const FourierPlan plan(100);
    Spectrum half(51), scratch;
    plan.forward(signal.data(), half.data(), scratch);
    const Spectrum expected = realFft(signal);
    for (int k = 0; k <= 50; ++k) EXPECT_LT(std::abs(half[k] - expected[k]), 1e-9);
    Spectrum low(half.begin(), half.begin() + 20);
    std::vector<double> back(100);
    plan.inverseLowBins(low.data(), low.size(), back.data(), scratch);
    Spectrum truncated = expected;
    for (int k = 20; k <= 50; ++k) truncated[k] = 0;
    const std::vector<double> reference = inverseRealFft(truncated, 100);
    for (int t = 0; t < 100; ++t) EXPECT_NEAR(back[t], reference[t], 1e-12);
    EXPECT_THROW(plan.inverseLowBins(half.data(), half.size(), back.data(), scratch), std::invalid_argument);
}

// Given the true sources, the row search (step (b) alone) must find the rows' global optima:
// delays to 1e-6 samples over the whole cycle, with and without positivity. The search is not
// exhaustive; on this data it misses about 1% of the delays, so 98% is required.
TEST(SeparationGroundTruth, RowSearchFindsTrueDelaysGivenTrueSources) {
    for (bool positive : {true, false}) {
        SyntheticMixtureOptions o = groundTruth(positive, 0.0, 11);
        o.rows = 100;
        o.harmonics = 8;
        o.maxDelay = -1;  // anywhere on the cycle
        const SyntheticMixture m = makeSyntheticMixture(o);
        SeparationOptions fit;
        fit.positive = positive;
        const RowFit rows = fitRowsToSources(m.X, m.sources, fit);
        int within = 0;
        for (Eigen::Index e = 0; e < m.delays.size(); ++e)
            within += std::abs(circularDifference(rows.delays.data()[e], m.delays.data()[e], 100)) < 1e-6;
        std::printf("[figures] rows given true sources, positive=%d: VAF %.15f, delays within 1e-6: %d/%d\n", positive,
                    rows.vaf, within, static_cast<int>(m.delays.size()));
        EXPECT_GT(rows.vaf, 0.998);
        EXPECT_GE(within, 0.98 * static_cast<double>(m.delays.size()));
    }
}

// The criterion, from a blind start (NMF + restarts, never the truth), positivity on.
TEST(SeparationGroundTruth, BlindFitRecoversSourcesWeightsAndDelaysAtOnePercentNoise) {
    for (std::uint64_t seed : {1, 2, 3}) {
        const SyntheticMixture m = makeSyntheticMixture(groundTruth(true, 0.01, seed));
        const SeparationResult fit = separate(m.X, blindFit(true));
        const auto r = compare(m, fit);
        std::printf(
            "[figures] blind, positive, 1%% noise, seed %d: VAF %.6f, worst source corr %.6f, delays within 0.5: "
            "%.1f%%, max delay error %.3f, iterations %zu (%s), restart %d\n",
            static_cast<int>(seed), fit.vaf, r.worstSourceCorrelation, 100 * r.delayFraction, r.maxDelayError,
            fit.history.size() - 1, stopReasonName(fit.stopReason), fit.restartUsed);
        EXPECT_GE(fit.vaf, 0.99);
        EXPECT_GE(r.worstSourceCorrelation, 0.99);
        EXPECT_GE(r.delayFraction, 0.95);
    }
}

TEST(SeparationGroundTruth, BlindFitIsExactWithoutNoise) {
    const SyntheticMixture m = makeSyntheticMixture(groundTruth(true, 0.0, 3));
    const SeparationResult fit = separate(m.X, blindFit(true));
    const auto r = compare(m, fit);
    std::printf(
        "[figures] blind, positive, 0%% noise, seed 3: 1 - VAF = %.3e, max delay error %.3e, max weight error %.3e\n",
        1 - fit.vaf, r.maxDelayError, r.maxWeightError);
    EXPECT_GT(fit.vaf, 1 - 1e-12);
    EXPECT_LT(r.maxDelayError, 1e-5);
    EXPECT_LT(r.maxWeightError, 1e-8);
    EXPECT_GT(r.worstSourceCorrelation, 1 - 1e-12);
}

TEST(SeparationInvariants, CostNeverIncreasesAndHistoryIsConsistent) {
    for (bool positive : {true, false}) {
        const SyntheticMixture m = makeSyntheticMixture(groundTruth(positive, 0.05, 4));
        SeparationOptions o = blindFit(positive);
        o.restarts = 1;
        o.maxIterations = 40;
        const SeparationResult fit = separate(m.X, o);
        ASSERT_GE(fit.history.size(), 2u);
        for (std::size_t t = 1; t < fit.history.size(); ++t) {
            EXPECT_LE(fit.history[t].cost, fit.history[t - 1].cost * (1 + 1e-12)) << "iteration " << t;
            EXPECT_EQ(fit.history[t].iteration, static_cast<int>(t));
        }
        EXPECT_NEAR(fit.history.back().vaf, fit.vaf, 1e-9);  // periodic: the fitted cost is the VAF's
        EXPECT_EQ(fit.weights.rows(), m.X.rows());
        if (positive) {
            EXPECT_GE(fit.weights.minCoeff(), 0.0);
        }
        EXPECT_LE(fit.delays.cwiseAbs().maxCoeff(), 25.0 + 1e-9);
        // Source evaluation at any sampling agrees with the coefficients; unit RMS.
        const Eigen::MatrixXd s = fit.sources.sample(100);
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(std::sqrt(s.row(j).squaredNorm() / 100), 1.0, 1e-9);
        EXPECT_NEAR(fit.sources.value(1, 12.5), fit.sources.sample(200)(1, 25), 1e-12);
        // The reconstruction is the model evaluated at the fitted parameters.
        const Eigen::MatrixXd again = reconstructRows(fit.sources, fit.weights, fit.delays, fit.rowMeans, 100);
        EXPECT_LT((again - fit.reconstruction).cwiseAbs().maxCoeff(), 1e-12);
    }
}

// Without delays the model is an instantaneous mixture: it cannot beat the SVD optimum.
TEST(SeparationInvariants, ZeroDelayBoundIsBoundedByPca) {
    const SyntheticMixture m = makeSyntheticMixture(groundTruth(false, 0.01, 5));
    SeparationOptions o = blindFit(false);
    o.maxDelay = 0;
    o.bandLimit = 0;
    o.restarts = 1;
    const SeparationResult fit = separate(m.X, o);
    EXPECT_EQ(fit.delays.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_LE(fit.vaf, pca(m.X, 3).vaf + 1e-12);
    EXPECT_GT(fit.vaf, pca(m.X, 3).vaf - 1e-3);
}

TEST(SeparationInvariants, ThreadsGiveIdenticalResults) {
    const SyntheticMixture m = makeSyntheticMixture(groundTruth(true, 0.01, 6));
    SeparationOptions o = blindFit(true);
    o.restarts = 2;
    o.maxIterations = 20;
    const SeparationResult one = separate(m.X, o);
    o.threads = 2;
    const SeparationResult two = separate(m.X, o);
    EXPECT_EQ(one.weights, two.weights);
    EXPECT_EQ(one.delays, two.delays);
    EXPECT_EQ(one.sources.coefficients, two.sources.coefficients);
    ASSERT_EQ(one.history.size(), two.history.size());
    for (std::size_t t = 0; t < one.history.size(); ++t) EXPECT_EQ(one.history[t].cost, two.history[t].cost);
}

// The page runs a fit's restarts in a pool of workers: each restart alone, then the best kept and
// polished, must be separate() itself, whatever order the restarts were computed in.
TEST(SeparationInvariants, RestartsRunApartGiveSeparateBitForBit) {
    for (const bool positive : {true, false}) {
        const SyntheticMixture m = makeSyntheticMixture(groundTruth(positive, 0.01, 9));
        SeparationOptions o = blindFit(positive);
        o.restarts = 3;
        o.maxIterations = 25;
        const SeparationResult whole = separate(m.X, o);
        std::vector<RestartFit> parts(3);
        for (const int r : {2, 0, 1}) parts[r] = separateRestart(m.X, o, r);
        const SeparationResult joined = separateRestarts(m.X, o, parts);
        EXPECT_EQ(whole.weights, joined.weights);
        EXPECT_EQ(whole.delays, joined.delays);
        EXPECT_EQ(whole.sources.coefficients, joined.sources.coefficients);
        EXPECT_EQ(whole.reconstruction, joined.reconstruction);
        EXPECT_EQ(whole.vaf, joined.vaf);
        EXPECT_EQ(whole.restartUsed, joined.restartUsed);
        EXPECT_EQ(whole.restartCosts, joined.restartCosts);
        EXPECT_EQ(whole.stopReason, joined.stopReason);
        ASSERT_EQ(whole.history.size(), joined.history.size());
        for (std::size_t t = 0; t < whole.history.size(); ++t) EXPECT_EQ(whole.history[t].cost, joined.history[t].cost);
        // The restarts really differ (otherwise the test would not see a wrong pick).
        EXPECT_NE(parts[0].rowCost, parts[1].rowCost);
    }
}

TEST(SeparationInvariants, RestartFitsAreChecked) {
    const SyntheticMixture m = makeSyntheticMixture(groundTruth(true, 0.01, 9));
    SeparationOptions o = blindFit(true);
    o.restarts = 2;
    o.maxIterations = 5;
    EXPECT_THROW(separateRestart(m.X, o, 2), std::invalid_argument);
    const RestartFit first = separateRestart(m.X, o, 0);
    EXPECT_THROW(separateRestarts(m.X, o, {first}), std::invalid_argument);         // one of two
    EXPECT_THROW(separateRestarts(m.X, o, {first, first}), std::invalid_argument);  // restart 0 twice
    o.sources += 1;
    o.restarts = 1;
    EXPECT_THROW(separateRestarts(m.X, o, {first}), std::invalid_argument);  // another number of sources
}

TEST(SeparationInvariants, ProgressIsReportedAndCancelStops) {
    const SyntheticMixture m = makeSyntheticMixture(groundTruth(true, 0.01, 7));
    SeparationOptions o = blindFit(true);
    std::vector<FitProgress> seen;
    o.progress = [&](const FitProgress& p) {
        seen.push_back(p);
        return p.iteration < 3;
    };
    const SeparationResult fit = separate(m.X, o);
    EXPECT_EQ(fit.stopReason, StopReason::Cancelled);
    ASSERT_EQ(seen.size(), 4u);  // iterations 0..3 of restart 0
    EXPECT_EQ(seen.back().iteration, 3);
    EXPECT_EQ(fit.history.size(), 4u);
    EXPECT_EQ(fit.restartCosts.size(), 1u);
    EXPECT_NEAR(seen.back().vaf, fit.vaf, 1e-9);
}

TEST(SeparationInvariants, NonPeriodicRowsAreZeroPadded) {
    const SyntheticMixture m = makeSyntheticMixture(groundTruth(true, 0.0, 8));
    SeparationOptions o = blindFit(true);
    o.periodic = false;
    o.restarts = 1;
    o.maxIterations = 30;
    const SeparationResult fit = separate(m.X, o);
    EXPECT_EQ(fit.period, 200);
    EXPECT_EQ(fit.reconstruction.cols(), 100);
    EXPECT_GT(fit.vaf, 0.9);
    EXPECT_LT(std::abs(fit.vaf - (1 - fit.cost / (m.X.colwise() - fit.rowMeans).squaredNorm())), 1e-12);
}

TEST(SeparationInvariants, BadInputIsNamed) {
    Eigen::MatrixXd X = Eigen::MatrixXd::Random(5, 20);
    SeparationOptions o;
    o.sources = 6;
    EXPECT_THROW(separate(X, o), std::invalid_argument);
    o.sources = 2;
    o.bandLimit = 10;
    try {
        separate(X, o);
        ADD_FAILURE() << "bandLimit 10 of 20 samples accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("bandLimit 10"), std::string::npos) << e.what();
    }
    o.bandLimit = 0;
    X(2, 7) = std::nan("");
    try {
        separate(X, o);
        ADD_FAILURE() << "NaN accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("X(2, 7)"), std::string::npos) << e.what();
    }
}

// The published limit is what separate() accepts: its largest source count fits, one more is refused.
TEST(SeparationInvariants, SourceLimitIsWhatSeparateAccepts) {
    const SeparationLimits limits = separationLimits();
    EXPECT_EQ(limits.maxSources, kMaxSmallSolve / 2);
    const Eigen::MatrixXd X = Eigen::MatrixXd::Random(limits.maxSources + 4, 40);
    SeparationOptions o;
    o.restarts = 1;
    o.maxIterations = 2;
    o.sources = limits.maxSources;
    const SeparationResult r = separate(X, o);
    EXPECT_EQ(r.sources.count(), limits.maxSources);
    EXPECT_TRUE(std::isfinite(r.vaf));
    o.sources = limits.maxSources + 1;
    try {
        separate(X, o);
        ADD_FAILURE() << "sources above the limit accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("must be between 1 and " + std::to_string(limits.maxSources)),
                  std::string::npos)
            << e.what();
    }
    o.sources = limits.minSources - 1;
    EXPECT_THROW(separate(X, o), std::invalid_argument);
}

TEST(SeparationInvariants, VafPerRowAndPerLabel) {
    Eigen::MatrixXd X(3, 4), Xhat(3, 4);
    X << 1, 2, 3, 4, 0, 0, 0, 0, 1, -1, 1, -1;
    Xhat << 1, 2, 3, 5, 0, 0, 0, 0, 1, -1, 1, -1;
    const Eigen::VectorXd perRow = vafPerRow(X, Xhat);
    EXPECT_NEAR(perRow(0), 1 - 1.0 / 5.0, 1e-15);  // ||x - mean||^2 = 5
    EXPECT_EQ(perRow(1), 1.0);
    EXPECT_EQ(perRow(2), 1.0);
    const std::vector<double> groups = vafByLabel(X, Xhat, {0, 1, 0});
    ASSERT_EQ(groups.size(), 2u);
    EXPECT_NEAR(groups[0], 1 - 1.0 / 9.0, 1e-15);
    EXPECT_THROW(vafByLabel(X, Xhat, {0, 1}), std::invalid_argument);
}
