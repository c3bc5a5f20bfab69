// Fourier and PCA: KissFFT's fractional delay equals the analytic shift; PCA is the SVD optimum.
#include "fourier.hpp"
#include "pca.hpp"
#include "portable_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace anechoic;

TEST(Fourier, KissFftFractionalDelayMatchesAnalyticShift) {
    const int n = 64;
    const double delay = 3.25;
    std::vector<double> signal(n), expected(n);
    for (int t = 0; t < n; ++t) {
        const double w = 2 * portable::kPi / n;
        signal[t] = std::sin(w * t) + 0.5 * std::cos(3 * w * t);
        expected[t] = std::sin(w * (t - delay)) + 0.5 * std::cos(3 * w * (t - delay));
    }
    const std::vector<double> delayed = circularDelay(signal, delay);
    for (int t = 0; t < n; ++t) EXPECT_NEAR(delayed[t], expected[t], 1e-12);
    const std::vector<double> back = inverseRealFft(realFft(signal), n);
    for (int t = 0; t < n; ++t) EXPECT_NEAR(back[t], signal[t], 1e-12);
}

TEST(Pca, PcaIsTheSvdOptimumAndExactAtFullRank) {
    std::mt19937 rng(7);
    std::normal_distribution<double> normal;
    Eigen::MatrixXd X(20, 50);
    for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = normal(rng);
    const PcaResult two = pca(X, 2);
    const Eigen::VectorXd s = two.singularValues;
    const double expected = s.tail(s.size() - 2).squaredNorm() / s.squaredNorm();
    EXPECT_NEAR(1.0 - two.vaf, expected, 1e-12);
    EXPECT_NEAR(pca(X, 20).vaf, 1.0, 1e-12);
    EXPECT_THROW(pca(X, 0), std::invalid_argument);
}

TEST(Pca, UnitRmsScalingMovesTheScaleIntoTheWeights) {
    std::mt19937 rng(11);
    std::normal_distribution<double> normal;
    Eigen::MatrixXd X(12, 40);
    for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = 3.0 * normal(rng) + 1.0;
    const PcaResult plain = pca(X, 3);
    PcaResult scaled = plain;
    scaleSourcesToUnitRms(scaled);
    for (Eigen::Index j = 0; j < 3; ++j) {
        EXPECT_NEAR(std::sqrt(scaled.sources.row(j).squaredNorm() / 40.0), 1.0, 1e-12);
        // A principal time course's RMS is its singular value over sqrt(samples).
        EXPECT_NEAR(scaled.weights.col(j).norm(), plain.singularValues(j) / std::sqrt(40.0), 1e-9);
    }
    EXPECT_LT((scaled.reconstruction() - plain.reconstruction()).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_EQ(scaled.vaf, plain.vaf);
    // A zero source (rank-deficient X) stays zero rather than becoming NaN.
    PcaResult zero = pca(Eigen::MatrixXd::Constant(4, 6, 2.0), 1);
    scaleSourcesToUnitRms(zero);
    EXPECT_TRUE(zero.sources.allFinite());
    EXPECT_TRUE(zero.weights.allFinite());
}
