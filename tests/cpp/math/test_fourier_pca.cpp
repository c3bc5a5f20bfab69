// Fourier and PCA: KissFFT's fractional delay equals the analytic shift; PCA is the SVD optimum.
#include "fourier.hpp"
#include "pca.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace anechoic;

TEST(Fourier, KissFftFractionalDelayMatchesAnalyticShift) {
    const int n = 64;
    const double delay = 3.25;
    std::vector<double> signal(n), expected(n);
    for (int t = 0; t < n; ++t) {
        const double w = 2 * M_PI / n;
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
