// The whole analysis pipeline on a small demo corpus made in the test (designed emotion effects
// are the ground truth), its invariants (weight vectors are the separation's weights, pooled VAF
// by hand), the size limit, cancellation, missing styles, threads, and the Bandai walks.
#include "analysis.hpp"
#include "bvh.hpp"
#include "demo_corpus.hpp"

#include "trial_sets.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

using namespace anechoic;

namespace {

using Corpus = anechoic::testing::ParsedTrials;
using anechoic::testing::demoTrials;

const Corpus& smallCorpus() {
    static const Corpus corpus = demoTrials(3, 2);
    return corpus;
}
const AnalysisResult& smallResult() {
    static const AnalysisResult result = analyse(smallCorpus().inputs, anechoic::testing::quickAnalysisOptions());
    return result;
}

int dofIndex(const AnalysisResult& r, const std::string& name) {
    const std::vector<std::string> names = r.dofNames();
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return static_cast<int>(i);
    return -1;
}

const DofEffect& effectOf(const AnalysisResult& r, const std::string& style, const std::string& dof) {
    for (const StyleFeatures& s : r.features)
        if (s.style == style) return s.dofs.at(static_cast<std::size_t>(dofIndex(r, dof)));
    throw std::runtime_error("no style " + style);
}

}  // namespace

TEST(Analysis, ShapesAndLabelsOfTheDemoCorpus) {
    const AnalysisResult& r = smallResult();
    ASSERT_EQ(r.dataset.trials.size(), 30u);
    for (const TrialSummary& t : r.dataset.trials) EXPECT_TRUE(t.usable) << t.name << ": " << t.reason;
    EXPECT_EQ(r.dataset.X.rows(), 30 * 10);
    EXPECT_EQ(r.dataset.X.cols(), 100);
    EXPECT_FALSE(r.cancelled);
    EXPECT_EQ(r.separation.weights.rows(), 300);
    EXPECT_EQ(r.emotionTrials.weights.rows(), 30);
    EXPECT_EQ(r.emotionTrials.weights.cols(), 30);  // 10 DoFs x 3 sources
    EXPECT_EQ(r.emotionTrials.neutral, "neutral");
    EXPECT_EQ(r.emotionTrials.styles[0], "neutral");
    EXPECT_EQ(r.emotionTrials.folds[0], "a01_neutral_1.bvh");
    EXPECT_TRUE(r.emotionTrials.actors.empty());  // only kept for actor offsets
    ASSERT_TRUE(r.emotionFitted) << r.emotionReason;
    EXPECT_EQ(r.emotion.model.styles, (std::vector<std::string>{"happy", "angry", "sad", "fearful"}));
    EXPECT_EQ(r.featureDescription.size(), 4u);
    EXPECT_EQ(r.gram.size(), 10u);
    EXPECT_EQ(r.vafPerDof.size(), 10u);
    EXPECT_EQ(r.vafPerTrial.size(), 30u);
}

TEST(Analysis, WeightAndDelayVectorsAreTheSeparationsRows) {
    const AnalysisResult& r = smallResult();
    const int n = 3;
    for (int sample = 0; sample < r.dataset.sampleCount(); ++sample)
        for (int dof = 0; dof < 10; ++dof)
            for (int j = 0; j < n; ++j) {
                const int row = sample * 10 + dof;
                EXPECT_EQ(r.dataset.rows[static_cast<std::size_t>(row)].dof, dof);
                EXPECT_EQ(r.emotionTrials.weights(sample, dof * n + j), r.separation.weights(row, j));
                EXPECT_EQ(r.sampleDelays(sample, dof * n + j), r.separation.delays(row, j));
            }
}

TEST(Analysis, VafPerDofAndTrialPoolRowsAndMatchTheOverallDefinition) {
    const AnalysisResult& r = smallResult();
    const Eigen::MatrixXd& X = r.dataset.X;
    const Eigen::MatrixXd& Xhat = r.separation.reconstruction;
    // By hand for the knee of the left leg: rows of that DoF pooled.
    const int knee = dofIndex(r, "knee_l.flexion");
    ASSERT_GE(knee, 0);
    double residual = 0, total = 0;
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
        if (r.dataset.rows[static_cast<std::size_t>(i)].dof != knee) continue;
        residual += (X.row(i) - Xhat.row(i)).squaredNorm();
        total += (X.row(i).array() - X.row(i).mean()).matrix().squaredNorm();
    }
    EXPECT_NEAR(r.vafPerDof[static_cast<std::size_t>(knee)], 1 - residual / total, 1e-12);
    EXPECT_NEAR(r.separation.vaf, varianceAccountedFor(X, Xhat), 1e-12);
    EXPECT_NEAR(r.pcaVaf, varianceAccountedFor(X, r.pca.reconstruction()), 1e-12);
    EXPECT_EQ(r.pca.weights.cols(), 3);
    for (double v : r.vafPerTrial) EXPECT_TRUE(v > 0.5 && v <= 1) << v;
    // The anechoic model with delays explains gait better than PCA with as many components.
    EXPECT_GT(r.separation.vaf, r.pcaVaf);
}

TEST(Analysis, EmotionModelFindsTheDesignedEffects) {
    // One source: its weight is the DoF's amplitude (unit-RMS source), so a_0 + C e reads as the
    // designed amplitude factors. (With n >= 2 this engine's sources come out correlated and the
    // weights of a DoF partly cancel, which spreads an effect over sources; see analysis.hpp.)
    AnalysisOptions o = anechoic::testing::quickAnalysisOptions();
    o.separation.sources = 1;
    const AnalysisResult r = analyse(smallCorpus().inputs, o);
    ASSERT_TRUE(r.emotionFitted) << r.emotionReason;
    // The demo corpus's design (demo_corpus.cpp): sad halves the arm swing, angry raises it by half.
    for (const char* arm : {"shoulder_l.flexion", "shoulder_r.flexion", "elbow_l.flexion", "elbow_r.flexion"}) {
        EXPECT_LT(effectOf(r, "sad", arm).changePercent, -30) << arm;
        EXPECT_GT(effectOf(r, "angry", arm).changePercent, 20) << arm;
        EXPECT_GT(effectOf(r, "happy", arm).changePercent, 20) << arm;
    }
    // Fear lowers knee amplitude (factor 0.70 by design, offset by its crouch).
    const double fearKnee =
        effectOf(r, "fearful", "knee_l.flexion").changePercent + effectOf(r, "fearful", "knee_r.flexion").changePercent;
    EXPECT_LT(fearKnee / 2, -5);
    // Amplitudes are in degrees: the neutral model's arm swing is near the measured RMS of the rows.
    const int shoulder = dofIndex(r, "shoulder_l.flexion");
    double measured = 0;
    int count = 0;
    for (int sample = 0; sample < r.dataset.sampleCount(); ++sample) {
        if (r.emotionTrials.styles[static_cast<std::size_t>(sample)] != "neutral") continue;
        const Eigen::RowVectorXd row = r.dataset.X.row(r.dataset.row(sample, shoulder));
        measured += std::sqrt((row.array() - row.mean()).square().mean());
        ++count;
    }
    EXPECT_NEAR(effectOf(r, "sad", "shoulder_l.flexion").neutralAmplitude, measured / count, 0.25 * measured / count);
    EXPECT_EQ(r.delays.styles.size(), 5u);
    EXPECT_EQ(r.delays.styles[0].style, "neutral");
    EXPECT_EQ(r.delays.styles[0].trials, 6);  // 3 actors x 2 takes of neutral walking, one cycle each
    EXPECT_FALSE(r.delays.summary.empty());
}

TEST(Analysis, GramMatricesOfUnitRmsSourcesAreExact) {
    const AnalysisResult& r = smallResult();
    const SourceSignals& s = r.separation.sources;
    Eigen::VectorXd delays(3);
    delays << 3.25, -7.5, 12.0;
    const Eigen::MatrixXd G = delayedSourceGram(s, delays);
    // Against a fine numerical integral over the cycle (8 points per sample).
    Eigen::MatrixXd fine = Eigen::MatrixXd::Zero(3, 3);
    const int steps = 8 * s.period;
    for (int k = 0; k < steps; ++k) {
        Eigen::Vector3d v;
        for (int j = 0; j < 3; ++j) v[j] = s.value(j, k * static_cast<double>(s.period) / steps - delays[j]);
        fine += v * v.transpose() / steps;
    }
    EXPECT_LT((G - fine).cwiseAbs().maxCoeff(), 1e-10);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(G(j, j), 1.0, 1e-9);  // unit RMS sources
    // A common shift of all delays changes nothing.
    EXPECT_LT((delayedSourceGram(s, delays.array() + 17.3) - G).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(Analysis, ThreadsGiveIdenticalResults) {
    const Corpus corpus = demoTrials(2, 1);
    AnalysisOptions one = anechoic::testing::quickAnalysisOptions(), two = anechoic::testing::quickAnalysisOptions();
    one.separation.restarts = two.separation.restarts = 2;
    one.separation.maxIterations = two.separation.maxIterations = 8;
    one.separation.threads = 1;
    two.separation.threads = 2;
    const AnalysisResult a = analyse(corpus.inputs, one), b = analyse(corpus.inputs, two);
    EXPECT_EQ(a.separation.weights, b.separation.weights);
    EXPECT_EQ(a.separation.delays, b.separation.delays);
    EXPECT_EQ(a.separation.sources.coefficients, b.separation.sources.coefficients);
    EXPECT_EQ(a.separation.vaf, b.separation.vaf);
    ASSERT_TRUE(a.emotionFitted && b.emotionFitted);
    EXPECT_EQ(a.emotion.model.styleEffects, b.emotion.model.styleEffects);
    EXPECT_EQ(a.featureDescription, b.featureDescription);
}

// The page builds X once for its pool of starts and hands that dataset to the join (builtDataset).
TEST(Analysis, ABuiltDatasetIsUsedAsItIsAndGivesTheSameAnalysis) {
    const Corpus corpus = demoTrials(2, 1);
    AnalysisOptions options = anechoic::testing::quickAnalysisOptions();
    options.separation.restarts = 2;
    options.separation.maxIterations = 8;
    const AnalysisResult direct = analyse(corpus.inputs, options);
    auto built = std::make_shared<Dataset>(buildDataset(corpus.inputs, options.dataset));
    options.builtDataset = built;
    const AnalysisResult reused = analyse(corpus.inputs, options);
    EXPECT_EQ(reused.dataset.X, direct.dataset.X);
    EXPECT_EQ(reused.separation.weights, direct.separation.weights);
    EXPECT_EQ(reused.separation.delays, direct.separation.delays);
    EXPECT_EQ(reused.separation.vaf, direct.separation.vaf);
    ASSERT_TRUE(reused.emotionFitted && direct.emotionFitted);
    EXPECT_EQ(reused.emotion.model.styleEffects, direct.emotion.model.styleEffects);
    // Used as it is, not rebuilt: a changed X is what the fit sees.
    built->X *= 2.0;
    const AnalysisResult scaled = analyse(corpus.inputs, options);
    EXPECT_EQ(scaled.dataset.X, 2.0 * direct.dataset.X);
}

TEST(Analysis, TooLargeInputIsRefusedBeforeAnyWorkWithTheLimitStated) {
    const Corpus& corpus = smallCorpus();
    AnalysisOptions o = anechoic::testing::quickAnalysisOptions();
    o.maxMatrixValues = 29 * 10 * 100;  // one file too many
    std::vector<AnalysisStage> stages;
    o.stage = [&](AnalysisStage s) { stages.push_back(s); };
    try {
        analyse(corpus.inputs, o);
        FAIL() << "not refused";
    } catch (const AnalysisTooLarge& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("300 rows x 100 samples = 30,000 values"), std::string::npos) << message;
        EXPECT_NE(message.find("the limit is 29,000 values"), std::string::npos) << message;
    }
    EXPECT_TRUE(stages.empty());  // one sample per file: known before the dataset is built
    // Every cycle: the count is known once the cycles are cut, still before the separation.
    o.dataset.selection = CycleSelection::Every;
    stages.clear();
    EXPECT_THROW(analyse(corpus.inputs, o), AnalysisTooLarge);
    EXPECT_EQ(stages, std::vector<AnalysisStage>{AnalysisStage::Dataset});
    // At the limit it runs.
    o.dataset.selection = CycleSelection::Middle;
    o.maxMatrixValues = 30 * 10 * 100;
    o.fitEmotions = false;
    o.separation.maxIterations = 2;
    EXPECT_NO_THROW(analyse(corpus.inputs, o));
    // The browser's limit: 20,000 rows of 100 samples.
    EXPECT_NO_THROW(checkMatrixSize(20000, 100, kBrowserMatrixValueLimit));
    EXPECT_THROW(checkMatrixSize(20001, 100, kBrowserMatrixValueLimit), AnalysisTooLarge);
    EXPECT_NO_THROW(checkMatrixSize(1u << 30, 100, 0));
}

TEST(Analysis, CancellingTheFitStopsThePipeline) {
    const Corpus corpus = demoTrials(2, 1);
    AnalysisOptions o = anechoic::testing::quickAnalysisOptions();
    int calls = 0;
    o.separation.progress = [&](const FitProgress&) { return ++calls < 3; };
    std::vector<AnalysisStage> stages;
    o.stage = [&](AnalysisStage s) { stages.push_back(s); };
    const AnalysisResult r = analyse(corpus.inputs, o);
    EXPECT_TRUE(r.cancelled);
    EXPECT_EQ(calls, 3);
    EXPECT_EQ(r.separation.stopReason, StopReason::Cancelled);
    EXPECT_FALSE(r.emotionFitted);
    EXPECT_EQ(stages, (std::vector<AnalysisStage>{AnalysisStage::Dataset, AnalysisStage::Separation}));
}

TEST(Analysis, WithoutTwoStylesTheEmotionModelIsSkippedWithAReason) {
    const Corpus neutral = demoTrials(3, 1, /*onlyNeutral=*/true);
    const AnalysisResult r = analyse(neutral.inputs, anechoic::testing::quickAnalysisOptions());
    EXPECT_FALSE(r.emotionFitted);
    EXPECT_NE(r.emotionReason.find("only the neutral style"), std::string::npos) << r.emotionReason;
    EXPECT_GT(r.separation.vaf, 0.9);  // the separation itself still ran

    AnalysisOptions o = anechoic::testing::quickAnalysisOptions();
    o.dataset.neutralStyle = "calm";
    const AnalysisResult none = analyse(demoTrials(1, 1).inputs, o);
    EXPECT_FALSE(none.emotionFitted);
    EXPECT_NE(none.emotionReason.find("\"calm\""), std::string::npos) << none.emotionReason;
}

TEST(Analysis, AnUnusableFileIsReportedAndTheOthersAnalysed) {
    Corpus corpus = demoTrials(2, 1);
    // A standing skeleton: two frames, no gait cycle.
    const Motion& first = *corpus.motions.front();
    Motion still = first;
    still.frameCount = 2;
    still.frames.resize(static_cast<std::size_t>(2 * still.channelCount));
    corpus.add("a09_neutral_1.bvh", writeBvh(still));
    const AnalysisResult r = analyse(corpus.inputs, anechoic::testing::quickAnalysisOptions());
    ASSERT_EQ(r.dataset.trials.size(), 11u);
    EXPECT_FALSE(r.dataset.trials.back().usable);
    EXPECT_FALSE(r.dataset.trials.back().reason.empty());
    EXPECT_TRUE(std::isnan(r.vafPerTrial.back()));
    EXPECT_EQ(r.dataset.X.rows(), 100);
    EXPECT_TRUE(r.emotionFitted) << r.emotionReason;
}

TEST(Analysis, NoUsableFileIsAnErrorListingEachReason) {
    Corpus corpus = demoTrials(1, 1);
    Corpus broken;
    Motion still = *corpus.motions.front();
    still.frameCount = 2;
    still.frames.resize(static_cast<std::size_t>(2 * still.channelCount));
    broken.add("still.bvh", writeBvh(still));
    try {
        analyse(broken.inputs, anechoic::testing::quickAnalysisOptions());
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("still.bvh: "), std::string::npos) << e.what();
    }
}

TEST(AnalysisShared, BandaiWalks) {
    if (!std::filesystem::exists(anechoic::testing::bandaiFolder()))
        GTEST_SKIP() << "shared data absent at " << anechoic::testing::bandaiFolder();
    const Corpus corpus = anechoic::testing::bandaiTrials();
    ASSERT_EQ(corpus.inputs.size(), 30u);
    AnalysisOptions o = anechoic::testing::quickAnalysisOptions();
    o.separation.restarts = 2;
    o.separation.maxIterations = 40;
    const AnalysisResult r = analyse(corpus.inputs, o);
    int usable = 0;
    for (const TrialSummary& t : r.dataset.trials) {
        usable += t.usable;
        if (t.name == "dataset-1_walk_normal_002.bvh") {
            EXPECT_FALSE(t.usable);
        }
    }
    EXPECT_EQ(usable, 29);
    EXPECT_EQ(r.dataset.X.rows(), 290);
    EXPECT_EQ(r.emotionTrials.neutral, "normal");
    // Real studio walks: anechoic (n = 3, positive) explains more than PCA with 3 components.
    EXPECT_GT(r.separation.vaf, 0.97);
    EXPECT_GT(r.separation.vaf, r.pcaVaf);
    ASSERT_TRUE(r.emotionFitted) << r.emotionReason;
    EXPECT_EQ(r.emotion.model.styles.size(), 14u);
    EXPECT_EQ(r.featureDescription.size(), 14u);
}
