// The paper's Fig. 1 on real walks: the Bandai walks (preset "paper": 10 flexion DoFs, middle
// cycle, N = 100) into X, VAF for n = 1..8 of PCA, FastICA, anechoic and anechoic + positivity.
// Skipped without the shared data.
#include "baselines.hpp"
#include "bvh.hpp"
#include "dataset.hpp"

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
