// Validation on new actors (issue 17, item 5): leave-one-group-out held-out VAF for the anechoic
// model, PCA and FastICA (separation/group_validation), the model order chosen from it, and the
// leave-one-actor-out classification of style from the weights (pipeline/validation). Ground
// truth: exact anechoic mixtures (the true n is known); the demo corpus with its 13 actors.
#include "anechoic_synthetic.hpp"
#include "validation.hpp"

#include "trial_sets.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

using namespace anechoic;

namespace {

GroupValidationOptions quickGroupOptions(int threads) {
    GroupValidationOptions o;
    o.minSources = 1;
    o.maxSources = 3;
    o.methods = {BaselineMethod::Pca, BaselineMethod::FastIca, BaselineMethod::AnechoicPositive};
    o.separation.restarts = 2;
    o.separation.maxIterations = 60;
    o.separation.seed = 5;
    o.separation.threads = threads;
    o.keepWeightsAt = 2;
    return o;
}

}  // namespace

TEST(GroupValidation, SmallestSufficientSources) {
    EXPECT_EQ(smallestSufficientSources({1, 2, 3, 4}, {0.90, 0.97, 0.974, 0.976}), 3);
    EXPECT_EQ(smallestSufficientSources({1, 2, 3, 4}, {0.90, 0.972, 0.974, 0.976}), 2);
    EXPECT_EQ(smallestSufficientSources({1, 2}, {0.5, 0.4}), 1);
    EXPECT_EQ(smallestSufficientSources({1, 2}, {NAN, NAN}), -1);
}

TEST(GroupValidation, ExactMixtureIsRecoveredOnHeldOutGroupsAtTheTrueOrder) {
    SyntheticMixtureOptions m;
    m.rows = 120;
    m.samples = 64;
    m.sources = 2;
    m.positive = true;
    m.maxDelay = 12;
    m.noise = 0.01;
    m.seed = 3;
    const SyntheticMixture mix = makeSyntheticMixture(m);
    std::vector<int> group(static_cast<std::size_t>(m.rows));
    for (int i = 0; i < m.rows; ++i)
        group[static_cast<std::size_t>(i)] = 10 + i % 6;  // 6 groups, ids need not start at 0

    const GroupValidationResult r = leaveOneGroupOut(mix.X, group, quickGroupOptions(1));
    ASSERT_EQ(r.groups.size(), 6u);
    ASSERT_EQ(r.sources, (std::vector<int>{1, 2, 3}));
    const std::vector<double>&pcaOut = r.heldOutVaf[0], &icaOut = r.heldOutVaf[1], &anechoicOut = r.heldOutVaf[2];
    // The sources learned on 5 groups explain the 6th as well as the data allow (1% noise).
    EXPECT_GT(anechoicOut[1], 0.995);
    EXPECT_GT(r.inSampleVaf[2][1], 0.995);
    EXPECT_LT(std::abs(anechoicOut[1] - r.inSampleVaf[2][1]), 0.002);
    // Delayed sources are not a 2-dimensional linear subspace: PCA needs more components.
    EXPECT_LT(pcaOut[1], anechoicOut[1] - 0.01);
    // FastICA spans PCA's subspace: the same held-out VAF up to rounding.
    for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(icaOut[c], pcaOut[c], 1e-6) << "n = " << c + 1;
    // PCA's in-sample VAF is the share of the singular values (the sweep's number).
    for (std::size_t c = 0; c < 3; ++c) EXPECT_GE(r.inSampleVaf[0][c] + 1e-12, pcaOut[c]);
    EXPECT_EQ(smallestSufficientSources(r.sources, anechoicOut), 2);
    ASSERT_EQ(r.folds.size(), 6u);
    for (const FoldWeights& f : r.folds) {
        EXPECT_EQ(f.testRows.size(), 20u);
        EXPECT_EQ(f.trainWeights.rows(), 100);
        EXPECT_EQ(f.testWeights.cols(), 2);
    }

    // Bit-identical for any thread count.
    const GroupValidationResult r2 = leaveOneGroupOut(mix.X, group, quickGroupOptions(2));
    EXPECT_EQ(r2.heldOutVaf, r.heldOutVaf);
    EXPECT_EQ(r2.inSampleVaf, r.inSampleVaf);
    for (std::size_t k = 0; k < r.folds.size(); ++k) {
        EXPECT_EQ(r2.folds[k].testWeights, r.folds[k].testWeights);
    }

    EXPECT_THROW(leaveOneGroupOut(mix.X, std::vector<int>(120, 0), quickGroupOptions(1)), std::invalid_argument);
    EXPECT_THROW(leaveOneGroupOut(mix.X, std::vector<int>(7, 0), quickGroupOptions(1)), std::invalid_argument);
}

TEST(ActorValidation, SaysWhyItCannotRun) {
    const Eigen::MatrixXd X = Eigen::MatrixXd::Random(6, 20);
    ActorValidationOptions o;
    const ActorValidation one = validateAcrossActors(X, 2, {"a", "a", "a"}, {"neutral", "sad", "sad"}, "neutral", o);
    EXPECT_FALSE(one.done);
    EXPECT_EQ(one.reason, "leave-one-actor-out needs at least 2 actors; the files name 1 (\"a\")");
    const ActorValidation unnamed = validateAcrossActors(X, 2, {"a", "", "b"}, {"neutral", "sad", "sad"}, "neutral", o);
    EXPECT_FALSE(unnamed.done);
    EXPECT_NE(unnamed.reason.find("1 of 3 samples come from files whose label names no actor"), std::string::npos)
        << unnamed.reason;
    EXPECT_THROW(validateAcrossActors(X, 4, {"a"}, {"sad"}, "neutral", o), std::invalid_argument);
    o.groupBy = "take";
    EXPECT_EQ(validateAcrossActors(X, 2, {"1", "1", "1"}, {"neutral", "sad", "sad"}, "neutral", o).reason,
              "leave-one-take-out needs at least 2 takes; the files name 1 (\"1\")");
    o.groupBy = "mood";
    EXPECT_THROW(validateAcrossActors(Dataset{}, o), std::invalid_argument);
}

TEST(ActorValidation, DemoCorpusGeneralisesToNewActorsAndSeparatesTheStyles) {
    // 13 actors x 5 styles x 1 take: every fold holds out one actor's 5 walks.
    const anechoic::testing::ParsedTrials corpus = anechoic::testing::demoTrials(13, 1);
    const Dataset data = buildDataset(corpus.inputs);
    ASSERT_EQ(data.sampleCount(), 65);
    ActorValidationOptions o;
    o.minSources = 3;
    o.maxSources = 3;
    o.classifySources = 3;
    o.positive = true;
    o.separation = anechoic::testing::quickAnalysisOptions().separation;
    o.separation.threads = 2;
    const auto started = std::chrono::steady_clock::now();
    const ActorValidation v = validateAcrossActors(data, o);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    ASSERT_TRUE(v.done) << v.reason;
    ASSERT_EQ(v.actors.size(), 13u);
    const double inSample = v.curves.inSampleVaf[2][0], heldOut = v.curves.heldOutVaf[2][0];
    EXPECT_LT(std::abs(heldOut - inSample), 0.01) << "in-sample " << inSample << ", held-out " << heldOut;
    EXPECT_EQ(v.chosenSources, 3);
    const StyleConfusion& c = v.confusion;
    ASSERT_EQ(c.styles.size(), 5u);
    EXPECT_EQ(c.styles[0], "neutral");
    EXPECT_EQ(c.counts.sum(), 65);
    for (int s = 0; s < 5; ++s) EXPECT_EQ(c.counts.row(s).sum(), 13) << c.styles[s];
    EXPECT_NEAR(c.chance, 0.2, 1e-12);
    EXPECT_GT(c.accuracy, 2.5 * c.chance) << "confusion:\n" << c.counts;
    std::cout << "demo 13 x 5 x 1, n = 3 positive: in-sample VAF " << inSample << ", held-out " << heldOut << " (PCA "
              << v.curves.heldOutVaf[0][0] << ", FastICA " << v.curves.heldOutVaf[1][0] << "); style accuracy "
              << c.accuracy << " (chance " << c.chance << "); " << seconds << " s on 2 threads\nconfusion:\n"
              << c.counts << '\n';
}
