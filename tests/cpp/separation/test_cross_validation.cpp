// Held-out VAF across trials on data made exactly from the anechoic model with 3 sources.
#include "anechoic_synthetic.hpp"
#include "cross_validation.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using namespace anechoic;

TEST(CrossValidation, HeldOutVafTracksTrainingAtTheTrueOrderAndStopsRisingPastIt) {
    SyntheticMixtureOptions data;
    data.rows = 80;  // 16 trials x 5 DoFs
    data.harmonics = 6;
    data.positive = true;
    data.maxDelay = 15;
    data.noise = 0.02;
    data.seed = 12;
    const SyntheticMixture m = makeSyntheticMixture(data);
    std::vector<int> trial(80);
    for (int i = 0; i < 80; ++i) trial[i] = i / 5;
    CrossValidationOptions o;
    o.folds = 4;
    o.minSources = 1;
    o.maxSources = 4;
    o.separation.positive = true;
    o.separation.bandLimit = 12;
    o.separation.maxDelay = 25;
    o.separation.restarts = 2;
    o.separation.maxIterations = 80;
    int reports = 0;
    o.progress = [&](const CrossValidationProgress& p) {
        ++reports;
        EXPECT_EQ(p.steps, 16);
        return true;
    };
    const CrossValidationResult r = crossValidateSources(m.X, trial, o);
    ASSERT_EQ(r.heldOutVaf.size(), 4u);
    EXPECT_EQ(reports, 16);
    for (std::size_t c = 0; c < r.sources.size(); ++c)
        std::printf("[figures] n=%d training VAF %.6f held-out VAF %.6f\n", r.sources[c], r.trainingVaf[c],
                    r.heldOutVaf[c]);
    EXPECT_GT(r.heldOutVaf[2], 0.995);
    EXPECT_NEAR(r.heldOutVaf[2], r.trainingVaf[2], 0.002);
    EXPECT_GT(r.heldOutVaf[2] - r.heldOutVaf[1], 0.01);  // the third source is real
    // Past the true order the held-out gain is at the noise level (much below the last real gain).
    EXPECT_LT(r.heldOutVaf[3] - r.heldOutVaf[2], 0.1 * (r.heldOutVaf[2] - r.heldOutVaf[1]));
    // Every trial's rows share one fold, folds balanced.
    std::vector<int> perFold(4, 0);
    for (int f : r.foldOfTrial) ++perFold[f];
    for (int c : perFold) EXPECT_EQ(c, 4);
    EXPECT_THROW(crossValidateSources(m.X, std::vector<int>(79, 0), o), std::invalid_argument);
}
