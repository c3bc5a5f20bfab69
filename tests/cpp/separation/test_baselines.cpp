// The sweep of the paper's Fig. 1 on data made exactly from the anechoic model.
#include "anechoic_synthetic.hpp"
#include "baselines.hpp"
#include "pca.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace anechoic;

namespace {
SweepOptions quickSweep() {
    SweepOptions o;
    o.minSources = 1;
    o.maxSources = 4;
    o.separation.bandLimit = 12;
    o.separation.maxDelay = 25;
    o.separation.restarts = 3;
    o.separation.maxIterations = 200;
    o.separation.seed = 42;
    return o;
}
}  // namespace

TEST(BaselineSweep, AnechoicBeatsLinearMethodsOnAnechoicDataAndPcaIsMonotone) {
    SyntheticMixtureOptions data;
    data.rows = 60;
    data.harmonics = 6;
    data.positive = true;
    data.maxDelay = 15;
    data.noise = 0.01;
    data.seed = 3;
    const SyntheticMixture m = makeSyntheticMixture(data);
    int calls = 0, finished = 0;
    SweepOptions o = quickSweep();
    o.progress = [&](const SweepProgress& p) {
        ++calls;
        if (p.iteration < 0) ++finished;
        EXPECT_EQ(p.cells, 16);
        return true;
    };
    const SweepResult r = baselineSweep(m.X, o);
    ASSERT_EQ(r.vaf.size(), 4u);
    EXPECT_FALSE(r.cancelled);
    EXPECT_EQ(finished, 16);
    EXPECT_GT(calls, finished);  // the anechoic fits report their iterations too
    for (std::size_t c = 0; c < r.sources.size(); ++c) {
        std::printf("[figures] n=%d  pca %.5f  fastica %.5f  anechoic %.5f  anechoic+ %.5f\n", r.sources[c],
                    r.vaf[0][c], r.vaf[1][c], r.vaf[2][c], r.vaf[3][c]);
        EXPECT_NEAR(r.vaf[0][c], pca(m.X, r.sources[c]).vaf, 1e-12);
        EXPECT_NEAR(r.vaf[1][c], r.vaf[0][c], 1e-9);  // same subspace
        if (c > 0) {
            EXPECT_GE(r.vaf[0][c], r.vaf[0][c - 1]);
        }
    }
    // The true model order: three positive anechoic sources explain the data (1% noise); PCA
    // needs far more. Unconstrained weights from a blind start stall in a local minimum here
    // (0.976 measured), so for them only the comparison with PCA is asserted.
    EXPECT_GT(r.vaf[3][2], 0.999);
    EXPECT_GT(r.vaf[2][2], r.vaf[0][3]);
    EXPECT_GT(r.vaf[3][2], r.vaf[0][3]);
}

TEST(BaselineSweep, CancelStopsAndKeepsFinishedCells) {
    SyntheticMixtureOptions data;
    data.rows = 30;
    data.seed = 4;
    const SyntheticMixture m = makeSyntheticMixture(data);
    SweepOptions o = quickSweep();
    o.progress = [](const SweepProgress& p) { return p.cell < 5; };
    const SweepResult r = baselineSweep(m.X, o);
    EXPECT_TRUE(r.cancelled);
    EXPECT_FALSE(std::isnan(r.vaf[0][3]));  // PCA row finished
    EXPECT_FALSE(std::isnan(r.vaf[1][0]));
    EXPECT_TRUE(std::isnan(r.vaf[3][3]));
    o.minSources = 0;
    EXPECT_THROW(baselineSweep(m.X, o), std::invalid_argument);
}

TEST(BaselineSweep, TableIsIdenticalForAnyThreadCountAndGrowsNByN) {
    SyntheticMixtureOptions data;
    data.rows = 40;
    data.positive = true;
    data.maxDelay = 15;
    data.noise = 0.01;
    data.seed = 5;
    const SyntheticMixture m = makeSyntheticMixture(data);
    SweepOptions o = quickSweep();
    o.separation.maxIterations = 40;
    std::vector<int> order;  // n of each finished cell, single thread
    o.progress = [&](const SweepProgress& p) {
        if (p.iteration < 0) order.push_back(p.sources);
        return true;
    };
    const SweepResult one = baselineSweep(m.X, o);
    o.progress = nullptr;
    o.separation.threads = 2;
    const SweepResult two = baselineSweep(m.X, o);
    o.separation.threads = 3;
    const SweepResult three = baselineSweep(m.X, o);
    for (std::size_t k = 0; k < one.methods.size(); ++k)
        for (std::size_t c = 0; c < one.sources.size(); ++c) {
            EXPECT_FALSE(std::isnan(one.vaf[k][c]));
            EXPECT_EQ(one.vaf[k][c], two.vaf[k][c]) << baselineMethodName(one.methods[k]) << " n=" << one.sources[c];
            EXPECT_EQ(one.vaf[k][c], three.vaf[k][c]) << baselineMethodName(one.methods[k]) << " n=" << one.sources[c];
        }
    // PCA's four cells first (one SVD), then the other methods n by n.
    const std::vector<int> expected{1, 2, 3, 4, 1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4};
    EXPECT_EQ(order, expected);
}
