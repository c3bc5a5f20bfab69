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

namespace {
SyntheticMixture threadCase() {
    SyntheticMixtureOptions data;
    data.rows = 40;
    data.positive = true;
    data.maxDelay = 15;
    data.noise = 0.01;
    data.seed = 5;
    return makeSyntheticMixture(data);
}
}  // namespace

// Both ways of refitting (warm chains, the default, and cold cells) give the same table for any
// thread count (warm: 1, 2, 3; cold: 1, 3) and finish their cells in the documented order. The warm
// start (n + 1 sources from the n-source fit plus the residual's best new source, from n = 3 on)
// never lowers the VAF as n grows; at the true order (3 positive sources) it can end below the cold
// refits on this mixture (measured: positive n = 3 0.9911 vs 0.9934; signed 0.99562 vs 0.99562),
// above it within 1e-5; on demo walks within 0.1 % (test_separation_real_walks).
TEST(BaselineSweep, TableIsIdenticalForAnyThreadCountAndTheWarmCurveIsMonotone) {
    const SyntheticMixture m = threadCase();
    std::vector<SweepResult> single;  // one thread: warm, then cold
    for (const bool warm : {true, false}) {
        SweepOptions o = quickSweep();
        o.separation.maxIterations = 40;
        o.warmStart = warm;
        std::vector<int> order;  // n of each finished cell, single thread
        o.progress = [&](const SweepProgress& p) {
            if (p.iteration < 0) order.push_back(p.sources);
            return true;
        };
        const SweepResult one = baselineSweep(m.X, o);
        single.push_back(one);
        o.progress = nullptr;
        for (const int threads : warm ? std::vector<int>{2, 3} : std::vector<int>{3}) {
            o.separation.threads = threads;
            const SweepResult other = baselineSweep(m.X, o);
            for (std::size_t k = 0; k < one.methods.size(); ++k)
                for (std::size_t c = 0; c < one.sources.size(); ++c) {
                    EXPECT_FALSE(std::isnan(one.vaf[k][c]));
                    EXPECT_EQ(one.vaf[k][c], other.vaf[k][c])
                        << baselineMethodName(one.methods[k]) << " n=" << one.sources[c] << " threads " << threads;
                }
        }
        // PCA's four cells first (one SVD), then n by n; warm: FastICA's four (quick) cells, then
        // the anechoic n = 1 cells and each anechoic method's n = 2..4 as one chain.
        const std::vector<int> expected = warm ? std::vector<int>{1, 2, 3, 4, 1, 2, 3, 4, 1, 1, 2, 3, 4, 2, 3, 4}
                                               : std::vector<int>{1, 2, 3, 4, 1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4};
        EXPECT_EQ(order, expected) << (warm ? "warm" : "cold");
    }
    const SweepResult& warm = single[0];
    const SweepResult& cold = single[1];
    for (std::size_t k = 2; k < 4; ++k) {  // anechoic, anechoic positive
        for (std::size_t c = 0; c < warm.sources.size(); ++c) {
            std::printf("[figures] %s n=%d warm %.6f cold %.6f\n", baselineMethodName(warm.methods[k]), warm.sources[c],
                        warm.vaf[k][c], cold.vaf[k][c]);
            if (c > 0) {
                EXPECT_GE(warm.vaf[k][c], warm.vaf[k][c - 1]);
            }
        }
        for (std::size_t c = 0; c < 2; ++c) EXPECT_EQ(warm.vaf[k][c], cold.vaf[k][c]);  // n = 1, 2: cold in both
        EXPECT_NEAR(warm.vaf[k][3], cold.vaf[k][3], 1e-5);
    }
}

TEST(SeparateFrom, RefusesAFitThatIsNotOneSourceFewer) {
    const SyntheticMixture m = threadCase();
    SeparationOptions o;
    o.sources = 2;
    o.restarts = 1;
    o.maxIterations = 5;
    const SeparationResult two = separate(m.X, o);
    EXPECT_THROW(separateFrom(m.X, two, o), std::invalid_argument);  // 2 -> 2
    o.sources = 3;
    const SeparationResult three = separateFrom(m.X, two, o);
    EXPECT_GE(three.vaf, two.vaf);
    EXPECT_EQ(three.restartCosts.size(), 1u);
    o.sources = 4;
    o.bandLimit = 5;  // another band limit: not the same problem
    EXPECT_THROW(separateFrom(m.X, three, o), std::invalid_argument);
}
