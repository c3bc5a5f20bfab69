// Validation on new actors (issue 17, item 5): leave-one-group-out held-out VAF for the anechoic
// model, PCA and FastICA (separation/group_validation), the model order chosen from it, and the
// leave-one-actor-out classification of style from the weights (pipeline/validation). Ground
// truth: exact anechoic mixtures (the true n is known); the demo corpus with its 13 actors.
#include "anechoic_synthetic.hpp"
#include "validation.hpp"

#include "trial_sets.hpp"

#include "refusal.hpp"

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

// An exact positive mixture of 2 delayed sources with 1% noise.
SyntheticMixture twoSourceMixture(int rows, int samples, double maxDelay, std::uint64_t seed) {
    SyntheticMixtureOptions m;
    m.rows = rows;
    m.samples = samples;
    m.sources = 2;
    m.positive = true;
    m.maxDelay = maxDelay;
    m.noise = 0.01;
    m.seed = seed;
    return makeSyntheticMixture(m);
}

}  // namespace

TEST(GroupValidation, SmallestSufficientSources) {
    EXPECT_EQ(smallestSufficientSources({1, 2, 3, 4}, {0.90, 0.97, 0.974, 0.976}), 3);
    EXPECT_EQ(smallestSufficientSources({1, 2, 3, 4}, {0.90, 0.972, 0.974, 0.976}), 2);
    EXPECT_EQ(smallestSufficientSources({1, 2}, {0.5, 0.4}), 1);
    EXPECT_EQ(smallestSufficientSources({1, 2}, {NAN, NAN}), -1);
}

TEST(GroupValidation, ExactMixtureIsRecoveredOnHeldOutGroupsAtTheTrueOrder) {
    const SyntheticMixture mix = twoSourceMixture(120, 64, 12, 3);
    std::vector<int> group(120);
    for (int i = 0; i < 120; ++i) group[static_cast<std::size_t>(i)] = 10 + i % 6;  // 6 groups, ids need not start at 0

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

// The page's pool computes the cells one by one in its workers, in whatever order they finish,
// and joins them: the result must be leaveOneGroupOut's, bit for bit, and a join of cells that
// are not this validation's must be refused, saying which.
TEST(GroupValidation, CellsComputedApartAndJoinedAreTheValidationToTheBit) {
    const SyntheticMixture mix = twoSourceMixture(60, 48, 8, 4);
    std::vector<int> group(60);
    for (int i = 0; i < 60; ++i) group[static_cast<std::size_t>(i)] = i % 4;
    GroupValidationOptions o = quickGroupOptions(1);
    o.separation.maxIterations = 20;
    const GroupValidationResult direct = leaveOneGroupOut(mix.X, group, o);

    const int count = groupValidationCellCount(mix.X, group, o);
    // (3 n x (4 folds + the in-sample fit)) for FastICA and the anechoic model, 5 PCA cells.
    ASSERT_EQ(count, 2 * 3 * 5 + 5);
    GroupValidationOptions join = o;
    for (int index = count; index-- > 0;) join.cells.push_back(groupValidationCell(mix.X, group, o, index));
    const GroupValidationResult joined = leaveOneGroupOut(mix.X, group, join);
    EXPECT_EQ(joined.sources, direct.sources);
    EXPECT_EQ(joined.groups, direct.groups);
    EXPECT_EQ(joined.heldOutVaf, direct.heldOutVaf);
    EXPECT_EQ(joined.inSampleVaf, direct.inSampleVaf);
    ASSERT_EQ(joined.folds.size(), direct.folds.size());
    for (std::size_t k = 0; k < direct.folds.size(); ++k) {
        EXPECT_EQ(joined.folds[k].trainRows, direct.folds[k].trainRows);
        EXPECT_EQ(joined.folds[k].trainWeights, direct.folds[k].trainWeights);
        EXPECT_EQ(joined.folds[k].testWeights, direct.folds[k].testWeights);
    }
    for (double v : joined.heldOutVaf[2]) EXPECT_TRUE(std::isfinite(v));

    const auto refusal = [&](const GroupValidationOptions& bad) {
        return anechoic::testing::refusalOf([&] { leaveOneGroupOut(mix.X, group, bad); });
    };
    GroupValidationOptions missing = join;
    missing.cells.pop_back();
    EXPECT_EQ(refusal(missing), "leaveOneGroupOut: 34 cells given to join, the validation has 35");
    GroupValidationOptions twice = join;
    twice.cells.back() = twice.cells.front();
    EXPECT_EQ(refusal(twice), "leaveOneGroupOut: cell 34 is given twice");
    GroupValidationOptions other = join;
    other.cells.front().index = 35;
    EXPECT_EQ(refusal(other), "leaveOneGroupOut: cell 35 is not one of 0..34");
    GroupValidationOptions fewerN = join;
    fewerN.maxSources = 2;  // the PCA cells (indices 30..34) then carry one value too many
    EXPECT_NE(refusal(fewerN).find("cells given to join, the validation has"), std::string::npos);
    GroupValidationOptions shape = join;
    for (GroupValidationCell& c : shape.cells)
        if (c.index == 30) c.values.pop_back();
    EXPECT_EQ(refusal(shape), "leaveOneGroupOut: cell 30 has 2 values, not 3: it was computed with other options");
    EXPECT_THROW(groupValidationCell(mix.X, group, o, count), std::invalid_argument);
}

TEST(ActorValidation, SaysWhyItCannotRun) {
    const Eigen::MatrixXd X = Eigen::MatrixXd::Random(6, 20);
    ActorValidationOptions o;
    const ActorValidation one = validateAcrossActors(X, 2, {"a", "a", "a"}, {"neutral", "sad", "sad"}, "neutral", o);
    EXPECT_FALSE(one.done);
    EXPECT_EQ(one.reason, "leave-one-actor-out needs at least 2 actors; the files name 1 (\"a\")");
    const ActorValidationCells none = actorValidationCells(X, 2, {"a", "a", "a"}, {"neutral", "sad", "sad"}, o);
    EXPECT_EQ(none.count, 0);
    EXPECT_EQ(none.reason, one.reason);  // the pool is told why, as the validation would say
    EXPECT_THROW(actorValidationCell(X, 2, {"a", "a", "a"}, {"neutral", "sad", "sad"}, o, 0), std::invalid_argument);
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
