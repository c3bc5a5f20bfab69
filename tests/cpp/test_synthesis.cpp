// Whole-body synthesis on a small demo corpus (3 actors x 5 styles x 2 takes, designed effects):
// one-hot style values reproduce that style's mean reconstructed cycle, the flexions of the
// synthesised poses are exactly the model's, a synthesised walk run back through the pipeline
// gives back its weights, BVH and CSV exports parse back, root speed matches the stride.
#include "analysis.hpp"
#include "bvh.hpp"
#include "demo_corpus.hpp"
#include "synthesis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <fstream>

using namespace anechoic;

namespace {

struct Corpus {
    std::vector<std::unique_ptr<Motion>> motions;
    std::vector<TrialInput> inputs;
};

const Corpus& corpus() {
    static const Corpus c = [] {
        Corpus out;
        DemoCorpusOptions options;
        options.actors = 3;
        options.takes = 2;
        for (const DemoTrialId& id : demoCorpusLayout(options)) {
            const DemoFile file = generateDemoFile(options, id);
            out.motions.push_back(std::make_unique<Motion>(readBvh(file.text, file.name)));
            TrialInput input;
            input.name = file.name;
            input.motion = out.motions.back().get();
            out.inputs.push_back(input);
        }
        return out;
    }();
    return c;
}

AnalysisOptions analysisOptions() {
    AnalysisOptions o;
    o.separation.sources = 3;
    o.separation.positive = true;
    o.separation.restarts = 1;
    o.separation.maxIterations = 25;
    o.separation.seed = 11;
    return o;
}

const AnalysisResult& analysis() {
    static const AnalysisResult result = analyse(corpus().inputs, analysisOptions());
    return result;
}

const Synthesizer& synthesizer() {
    static const Synthesizer s(buildSynthesisModel(analysis(), corpus().inputs));
    return s;
}

Eigen::VectorXd oneHot(int style) {  // -1 = neutral
    Eigen::VectorXd e = Eigen::VectorXd::Zero(synthesizer().model().styleCount());
    if (style >= 0) e[style] = 1.0;
    return e;
}

std::string styleName(int style) { return style < 0 ? synthesizer().model().neutral : synthesizer().model().styles[style]; }

// Mean over the style's samples of the separation's reconstruction of each DoF (dofs x N).
Eigen::MatrixXd meanReconstructedCycle(const std::string& style) {
    const AnalysisResult& r = analysis();
    const int dofs = static_cast<int>(r.dataset.dofs.size());
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(dofs, r.dataset.samples);
    int count = 0;
    for (int s = 0; s < r.dataset.sampleCount(); ++s) {
        if (r.emotionTrials.styles[s] != style) continue;
        ++count;
        for (int d = 0; d < dofs; ++d) sum.row(d) += r.separation.reconstruction.row(r.dataset.row(s, d));
    }
    return sum / count;
}

double vaf(const Eigen::MatrixXd& truth, const Eigen::MatrixXd& estimate) {
    const Eigen::MatrixXd centred = truth.colwise() - truth.rowwise().mean();
    return 1.0 - (truth - estimate).squaredNorm() / centred.squaredNorm();
}

Dataset datasetOf(const Motion& motion, const std::string& name) {
    TrialInput input;
    input.name = name;
    input.motion = &motion;
    DatasetOptions options = analysisOptions().dataset;
    options.selection = CycleSelection::Mean;
    return buildDataset({input}, options);
}

}  // namespace

TEST(Synthesis, ModelHoldsEveryStyleAndAppliesEveryFlexion) {
    const SynthesisModel& m = synthesizer().model();
    EXPECT_EQ(m.neutral, "neutral");
    EXPECT_EQ(m.styleCount(), 4);
    ASSERT_EQ(m.dofs.size(), 10u);
    for (const SynthesisDof& d : m.dofs) EXPECT_TRUE(d.applied) << d.dof.name();
    for (int count : m.cyclesAveraged) EXPECT_GE(count, 6);
    EXPECT_EQ(m.referenceTrial, corpus().inputs[0].name);
}

TEST(Synthesis, OneHotReproducesTheStyleMeanReconstructedCycle) {
    const AnalysisResult& r = analysis();
    const int N = r.dataset.samples;
    for (int style = -1; style < synthesizer().model().styleCount(); ++style) {
        const BlendedStyle b = synthesizer().blend(oneHot(style));
        const Eigen::MatrixXd expected = meanReconstructedCycle(styleName(style));
        // The model's trajectories (a_0 + C e, mean delays, mean DoF means).
        Eigen::MatrixXd model(expected.rows(), N);
        for (int d = 0; d < model.rows(); ++d)
            for (int k = 0; k < N; ++k) model(d, k) = synthesizer().dofValue(b, d, static_cast<double>(k) / N);
        EXPECT_GE(vaf(expected, model), 0.95) << styleName(style);
        // The walk itself, measured by the pipeline on the exported BVH.
        const std::string name = "synth_" + styleName(style) + ".bvh";
        const Motion walk = readBvh(synthesisBvh(synthesizer(), oneHot(style), 4, 120), name);
        const Dataset measured = datasetOf(walk, name);
        ASSERT_TRUE(measured.trials[0].usable) << measured.trials[0].reason;
        // Phase 0 is where the gait stage sees the right-foot contact; on a synthesised walk it may
        // see it a little later than in the data's average, so the cycle is compared at the best
        // common circular shift (one lag for all DoFs).
        double walkedVaf = -1e300;
        int bestLag = 0;
        for (int lag = -N / 2; lag < N / 2; ++lag) {
            Eigen::MatrixXd walked(expected.rows(), N);
            for (int d = 0; d < walked.rows(); ++d)
                for (int k = 0; k < N; ++k) walked(d, k) = measured.X(measured.row(0, d), ((k + lag) % N + N) % N);
            if (vaf(expected, walked) > walkedVaf) {
                walkedVaf = vaf(expected, walked);
                bestLag = lag;
            }
        }
        EXPECT_LE(std::abs(bestLag), N / 4) << styleName(style);
        EXPECT_GE(walkedVaf, 0.95) << styleName(style);
        std::cout << "[ synthesis ] " << styleName(style) << ": VAF model " << vaf(expected, model) << ", walked BVH " << walkedVaf
                  << " (phase shift " << bestLag << " of " << N << " samples)\n";
    }
}

TEST(Synthesis, PosesCarryTheModelledFlexionsExactly) {
    const Synthesizer& s = synthesizer();
    const SynthesisModel& m = s.model();
    const BlendedStyle b = s.blend(oneHot(1) * 1.5 - oneHot(3) * 0.5);
    Motion walk = s.motion(b.styleValues, 1, 60);
    const SkeletonTrack track = sampleSkeleton(walk, m.positionsReplaceOffsets ? PositionChannels::ReplaceOffset : PositionChannels::AddToOffset);
    for (int f = 0; f < walk.frameCount; ++f) {
        const double phase = f * walk.frameTime / b.cycleSeconds;
        for (int d = 0; d < static_cast<int>(m.dofs.size()); ++d) {
            const AngleJointFrames& fr = m.dofs[d].frames;
            const double measured = anglesBetweenFrames(m.dofs[d].dof.joint, track.rotation(f, fr.parentJoint).toRotationMatrix() * fr.parentLocal,
                                                        track.rotation(f, fr.childJoint).toRotationMatrix() * fr.childLocal, fr.side)[0];
            const double target = s.flexionTarget(b, d, phase - std::floor(phase));
            EXPECT_NEAR(std::remainder(measured - target, 360.0), 0.0, 1e-6) << m.dofs[d].dof.name() << " frame " << f;
        }
    }
}

TEST(Synthesis, SynthesisedWalkGivesBackItsWeights) {
    const Synthesizer& s = synthesizer();
    const AnalysisResult& r = analysis();
    SeparationOptions fit = analysisOptions().separation;
    for (int style : {-1, 1, 2}) {  // neutral, and two emotions
        const Eigen::VectorXd e = oneHot(style);
        const std::string name = "synth_" + styleName(style) + ".bvh";
        const Motion walk = readBvh(synthesisBvh(s, e, 4, 120), name);
        const Dataset measured = datasetOf(walk, name);
        ASSERT_TRUE(measured.trials[0].usable) << measured.trials[0].reason;
        const RowFit rows = fitRowsToSources(measured.X, r.separation.sources, fit);
        const Eigen::VectorXd expected = s.blend(e).weights;
        Eigen::VectorXd got(expected.size());
        for (int d = 0; d < static_cast<int>(measured.dofs.size()); ++d)
            for (int j = 0; j < r.separation.sources.count(); ++j) got[d * r.separation.sources.count() + j] = rows.weights(d, j);
        const double relative = (got - expected).norm() / expected.norm();
        EXPECT_LT(relative, 0.15) << styleName(style);
        EXPECT_GT(rows.vaf, 0.95) << styleName(style);
        std::cout << "[ synthesis ] " << styleName(style) << ": weights back within " << 100 * relative << "% (VAF " << rows.vaf << ")\n";
    }
}

TEST(Synthesis, ExportParsesBackIdentically) {
    const Synthesizer& s = synthesizer();
    const Eigen::VectorXd e = oneHot(0) * 0.7 + oneHot(2) * 0.4;
    const Motion walk = s.motion(e, 2.5, 50);
    EXPECT_EQ(walk.frameCount, static_cast<int>(std::floor(2.5 * s.cycleSeconds(e) * 50 + 1e-9)) + 1);
    const BvhParseResult parsed = parseBvh(synthesisBvh(s, e, 2.5, 50), "walk.bvh");
    ASSERT_TRUE(parsed.ok());
    const Motion& back = *parsed.motion;
    ASSERT_EQ(back.joints.size(), walk.joints.size());
    for (std::size_t j = 0; j < walk.joints.size(); ++j) {
        EXPECT_EQ(back.joints[j].name, walk.joints[j].name);
        EXPECT_EQ(back.joints[j].channels, walk.joints[j].channels);
    }
    ASSERT_EQ(back.frameCount, walk.frameCount);
    EXPECT_NEAR(back.frameTime, 0.02, 1e-9);
    for (std::size_t i = 0; i < walk.frames.size(); ++i) ASSERT_NEAR(back.frames[i], walk.frames[i], 1e-6) << i;
}

TEST(Synthesis, PointsCsvAndViewerPositionsAgree) {
    const Synthesizer& s = synthesizer();
    const Eigen::VectorXd e = oneHot(3);
    const std::string csv = synthesisPointsCsv(s, e, 1, 30);
    std::istringstream lines(csv);
    std::string header, first;
    std::getline(lines, header);
    std::getline(lines, first);
    const int points = s.model().pointCount();
    EXPECT_EQ(std::count(header.begin(), header.end(), ','), 1 + 3 * points);
    EXPECT_EQ(header.rfind("frame,time,", 0), 0u);
    const std::vector<double> viewer = s.pointPositions(e, 30);
    ASSERT_EQ(viewer.size(), static_cast<std::size_t>(30 * points * 3));
    std::istringstream cells(first);
    std::string cell;
    std::vector<double> values;
    while (std::getline(cells, cell, ',')) values.push_back(std::stod(cell));
    ASSERT_EQ(values.size(), static_cast<std::size_t>(2 + 3 * points));
    for (int i = 0; i < 3 * points; ++i) EXPECT_NEAR(values[2 + i], viewer[i], 1e-5 * (1 + std::abs(viewer[i])));
    const auto rows = std::count(csv.begin(), csv.end(), '\n');
    EXPECT_EQ(rows, 1 + s.motion(e, 1, 30).frameCount);
}

TEST(Synthesis, RootSpeedMatchesTheStrideAndCycleDuration) {
    const Synthesizer& s = synthesizer();
    for (int style = -1; style < s.model().styleCount(); ++style) {
        const Eigen::VectorXd e = oneHot(style);
        const std::string name = "synth_" + styleName(style) + ".bvh";
        const Motion walk = readBvh(synthesisBvh(s, e, 5, 120), name);
        const Dataset measured = datasetOf(walk, name);
        const GaitAnalysis& gait = measured.trials[0].gait;
        ASSERT_TRUE(gait.usable) << gait.reason;
        EXPECT_NEAR(gait.cycleDuration, s.cycleSeconds(e), 0.03 * s.cycleSeconds(e)) << styleName(style);
        const Eigen::Vector3d stride = s.stride(e);
        const double horizontal = std::hypot(stride.x(), stride.z());  // the demo skeleton is Y-up
        EXPECT_NEAR(gait.speed, horizontal * gait.unitScale / s.cycleSeconds(e), 0.05 * gait.speed) << styleName(style);
    }
    // Styles differ in cycle duration as the data do (the demo's designed cadence changes).
    EXPECT_NE(s.cycleSeconds(oneHot(-1)), s.cycleSeconds(oneHot(3)));
}

TEST(Synthesis, BlendsAreLinearInTheStyleValues) {
    const Synthesizer& s = synthesizer();
    const Eigen::VectorXd a = oneHot(0), b = oneHot(2) * 2.0 - oneHot(1);
    const BlendedStyle ba = s.blend(a), bb = s.blend(b), mid = s.blend(0.5 * (a + b));
    EXPECT_LT((mid.weights - 0.5 * (ba.weights + bb.weights)).norm(), 1e-12);
    EXPECT_NEAR(mid.cycleSeconds, 0.5 * (ba.cycleSeconds + bb.cycleSeconds), 1e-12);
    EXPECT_LT((mid.channelCoefficients - 0.5 * (ba.channelCoefficients + bb.channelCoefficients)).norm(), 1e-9);
}

TEST(Synthesis, RefusesBadInput) {
    const Synthesizer& s = synthesizer();
    EXPECT_THROW(s.blend(Eigen::VectorXd::Zero(2)), std::invalid_argument);
    Eigen::VectorXd nan = oneHot(0);
    nan[0] = std::nan("");
    EXPECT_THROW(s.blend(nan), std::invalid_argument);
    EXPECT_THROW(s.motion(oneHot(0), 0, 60), std::invalid_argument);
    EXPECT_THROW(s.motion(oneHot(0), 1e9, 60), std::invalid_argument);
    EXPECT_THROW(s.pointPositions(oneHot(0), 0), std::invalid_argument);
    EXPECT_THROW(styleValuesFrom(s.model(), {{"joyful", 1.0}}), std::invalid_argument);
    EXPECT_EQ(styleValuesFrom(s.model(), {{"sad", 0.5}})[2], 0.5);
    // An analysis without an emotion model, and a mismatched trial list.
    AnalysisResult noEmotion = analysis();
    noEmotion.emotionFitted = false;
    EXPECT_THROW(buildSynthesisModel(noEmotion, corpus().inputs), std::invalid_argument);
    std::vector<TrialInput> fewer(corpus().inputs.begin(), corpus().inputs.begin() + 3);
    EXPECT_THROW(buildSynthesisModel(analysis(), fewer), std::invalid_argument);
}
