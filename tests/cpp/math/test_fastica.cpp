// FastICA and PCA, the linear baselines, against ground truth and the SVD optimum.
#include "fastica.hpp"
#include "pca.hpp"
#include "seeded_random.hpp"

#include <gtest/gtest.h>
#include <Eigen/SVD>

#include <cmath>

using namespace anechoic;

namespace {
double correlation(const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& b) {
    const Eigen::RowVectorXd x = a.array() - a.mean(), y = b.array() - b.mean();
    return x.dot(y) / std::sqrt(x.squaredNorm() * y.squaredNorm());
}
}  // namespace

// The textbook case: a uniform and a Laplacian source, mixed into 6 rows.
TEST(FastIca, SeparatesUniformAndLaplacianSourcesUpToPermutationSignAndScale) {
    const int N = 4000;
    SeededRandom random(5);
    Eigen::MatrixXd S(2, N);
    for (int t = 0; t < N; ++t) {
        S(0, t) = random.uniform(-1.0, 1.0);
        const double u = random.uniform() - 0.5;
        S(1, t) = (u < 0 ? 1.0 : -1.0) * std::log(1.0 - 2.0 * std::abs(u));
    }
    Eigen::MatrixXd A(6, 2);
    for (Eigen::Index e = 0; e < A.size(); ++e) A.data()[e] = random.uniform(-1.0, 1.0);
    const Eigen::MatrixXd X = (A * S).colwise() + Eigen::VectorXd::LinSpaced(6, -3, 3);
    FastIcaOptions o;
    o.components = 2;
    o.seed = 9;
    const FastIcaResult r = fastIca(X, o);
    EXPECT_TRUE(r.converged);
    const double direct =
        std::abs(correlation(r.sources.row(0), S.row(0))) + std::abs(correlation(r.sources.row(1), S.row(1)));
    const double swapped =
        std::abs(correlation(r.sources.row(0), S.row(1))) + std::abs(correlation(r.sources.row(1), S.row(0)));
    const int first = direct >= swapped ? 0 : 1;
    EXPECT_GT(std::abs(correlation(r.sources.row(0), S.row(first))), 0.99);
    EXPECT_GT(std::abs(correlation(r.sources.row(1), S.row(1 - first))), 0.99);
    EXPECT_NEAR(r.vaf, 1.0, 1e-10);  // two sources explain a rank-2 mixture exactly
    // Unit variance, uncorrelated sources.
    const Eigen::MatrixXd cov = r.sources * r.sources.transpose() / N;
    EXPECT_LT((cov - Eigen::MatrixXd::Identity(2, 2)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(FastIca, LeastSquaresWeightsGivePcaVaf) {
    SeededRandom random(7);
    Eigen::MatrixXd X(40, 100);
    for (Eigen::Index e = 0; e < X.size(); ++e) X.data()[e] = random.normal();
    for (int n : {1, 3, 6}) {
        FastIcaOptions o;
        o.components = n;
        const FastIcaResult r = fastIca(X, o);
        EXPECT_NEAR(r.vaf, pca(X, n).vaf, 1e-10) << "n = " << n;
    }
    FastIcaOptions bad;
    bad.components = 0;
    EXPECT_THROW(fastIca(X, bad), std::invalid_argument);
}

// PCA's reconstruction error is the sum of the discarded squared singular values (Eckart-Young).
TEST(Pca, EqualsTheSvdOptimumAndVafNeverDecreases) {
    SeededRandom random(11);
    Eigen::MatrixXd X(30, 50);
    for (Eigen::Index e = 0; e < X.size(); ++e) X.data()[e] = random.normal() + 0.1 * (e % 7);
    const Eigen::MatrixXd centred = X.colwise() - X.rowwise().mean();
    const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
    double previous = 0;
    for (int n = 1; n <= 10; ++n) {
        const PcaResult r = pca(X, n);
        const double discarded = sigma.tail(sigma.size() - n).squaredNorm();
        EXPECT_NEAR((X - r.reconstruction()).squaredNorm(), discarded, 1e-9 * sigma.squaredNorm());
        EXPECT_NEAR(r.vaf, 1.0 - discarded / sigma.squaredNorm(), 1e-12);
        EXPECT_GE(r.vaf, previous - 1e-15);
        previous = r.vaf;
    }
}
