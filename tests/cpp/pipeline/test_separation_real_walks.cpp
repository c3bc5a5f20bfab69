// The paper's Fig. 1 on real walks: the Bandai walks (preset "paper": 10 flexion DoFs, middle
// cycle, N = 100) into X, VAF for n = 1..8 of PCA, FastICA, anechoic and anechoic + positivity.
// Skipped without the shared data. And the warm-started sweep against the cold one on demo walks.
#include "baselines.hpp"
#include "bvh.hpp"
#include "dataset.hpp"
#include "demo_corpus.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace anechoic;

TEST(SeparationRealData, BandaiWalksVafTable) {
    const std::string dir = std::string(ANECHOIC_SHARED_DATA) + "/bandai-d1-walk/";
    if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "shared data not found at " << dir;
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        if (entry.path().extension() == ".bvh") names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    std::vector<Motion> motions;
    motions.reserve(names.size());
    for (const std::string& name : names) {
        std::ifstream in(dir + name, std::ios::binary);
        std::ostringstream s;
        s << in.rdbuf();
        motions.push_back(readBvh(s.str(), name));
    }
    std::vector<TrialInput> inputs;
    for (std::size_t i = 0; i < motions.size(); ++i) inputs.push_back({names[i], &motions[i], std::nullopt});
    const Dataset d = buildDataset(inputs);
    ASSERT_GT(d.X.rows(), 100);
    SweepOptions o;
    // Bounded work so the suite stays quick; more restarts and iterations raise the anechoic
    // columns in the fourth decimal (3 x 150 gave .99745 / .99646 at n = 3).
    o.separation.restarts = 2;
    o.separation.maxIterations = 60;
    const SweepResult r = baselineSweep(d.X, o);
    std::printf("[figures] Bandai walks: %d rows x %d samples (%d trials x %d DoFs)\n", static_cast<int>(d.X.rows()),
                static_cast<int>(d.X.cols()), d.sampleCount(), static_cast<int>(d.dofs.size()));
    std::printf("[figures]  n      pca  fastica  anechoic  anechoic+\n");
    for (std::size_t c = 0; c < r.sources.size(); ++c)
        std::printf("[figures] %2d  %.5f  %.5f   %.5f    %.5f\n", r.sources[c], r.vaf[0][c], r.vaf[1][c], r.vaf[2][c],
                    r.vaf[3][c]);
    for (std::size_t c = 0; c < r.sources.size(); ++c) {
        EXPECT_NEAR(r.vaf[1][c], r.vaf[0][c], 1e-8);
        if (c > 0) {
            EXPECT_GE(r.vaf[0][c], r.vaf[0][c - 1]);
        }
        // The anechoic model contains the instantaneous one (tau = 0), so it is never far below PCA.
        EXPECT_GT(r.vaf[2][c], r.vaf[0][c] - 0.01);
    }
    // The paper's claim: 3 anechoic sources explain as much as PCA with about 6.
    EXPECT_GE(r.vaf[2][2], 0.99);
    EXPECT_GE(r.vaf[3][2], r.vaf[0][3]);
}

// The sweep's warm start (each n + 1 from the n-source fit, the default) against cold refits on
// demo walks (10 walks, 100 rows, positive weights): every VAF within 0.1 % of the cold one and none
// falling with n (measured n = 3..5: 0.99654 / 0.99851 / 0.99914 vs cold 0.99604 / 0.99829 / 0.99905;
// signed weights alike, 0.99699 / 0.99851 / 0.99925 vs 0.99684 / 0.99849 / 0.99919).
TEST(SeparationDemoWalks, WarmStartedSweepIsMonotoneAndWithinATenthOfAPercentOfTheColdOne) {
    const DemoCorpusOptions demo{2007, 2, 1, 60};
    std::vector<Motion> motions;
    for (const DemoTrialId& id : demoCorpusLayout(demo)) motions.push_back(generateDemoWalk(demo, id).motion);
    std::vector<TrialInput> inputs;
    for (std::size_t i = 0; i < motions.size(); ++i)
        inputs.push_back({"walk" + std::to_string(i) + ".bvh", &motions[i], std::nullopt});
    const Dataset d = buildDataset(inputs);
    ASSERT_EQ(d.X.rows(), 100);
    SweepOptions o;
    o.maxSources = 4;
    o.methods = {BaselineMethod::AnechoicPositive};
    o.separation.maxIterations = 30;
    const SweepResult warm = baselineSweep(d.X, o);
    o.warmStart = false;
    const SweepResult cold = baselineSweep(d.X, o);
    for (std::size_t k = 0; k < warm.methods.size(); ++k)
        for (std::size_t c = 0; c < warm.sources.size(); ++c) {
            std::printf("[figures] demo %s n=%d warm %.6f cold %.6f\n", baselineMethodName(warm.methods[k]),
                        warm.sources[c], warm.vaf[k][c], cold.vaf[k][c]);
            EXPECT_GT(warm.vaf[k][c], cold.vaf[k][c] - 1e-3) << baselineMethodName(warm.methods[k]) << " n=" << c + 1;
            if (c > 0) {
                EXPECT_GE(warm.vaf[k][c], warm.vaf[k][c - 1]);
            }
        }
}
