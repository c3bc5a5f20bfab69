// Whole-body synthesis on a small demo corpus (3 actors x 5 styles x 2 takes, designed effects):
// one-hot style values reproduce that style's mean reconstructed cycle, the flexions of the
// synthesised poses are exactly the model's, a synthesised walk run back through the pipeline
// gives back its weights, BVH and CSV exports parse back, root speed matches the stride.
#include "analysis.hpp"
#include "bvh.hpp"
#include "demo_corpus.hpp"
#include "euler.hpp"
#include "flexion_setting.hpp"
#include "joint_roles.hpp"
#include "plausibility.hpp"
#include "portable_math.hpp"
#include "synthesis.hpp"

#include "trial_sets.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

using namespace anechoic;

namespace {

const anechoic::testing::ParsedTrials& corpus() {
    static const anechoic::testing::ParsedTrials c = anechoic::testing::demoTrials(3, 2);
    return c;
}

const AnalysisResult& analysis() {
    static const AnalysisResult result = analyse(corpus().inputs, anechoic::testing::quickAnalysisOptions());
    return result;
}

// The default: feet locked (GroundContact::lockFeet).
const Synthesizer& synthesizer() {
    static const Synthesizer s(buildSynthesisModel(analysis(), corpus().inputs));
    return s;
}

// Free feet: hip and knee carry the model's values exactly (the foot lock moves them).
SynthesisModel freeFeet(SynthesisModel m) {
    m.ground.lockFeet = false;
    return m;
}
const Synthesizer& freeSynthesizer() {
    static const Synthesizer s(freeFeet(synthesizer().model()));
    return s;
}

Eigen::VectorXd oneHot(int style) {  // -1 = neutral
    Eigen::VectorXd e = Eigen::VectorXd::Zero(synthesizer().model().styleCount());
    if (style >= 0) e[style] = 1.0;
    return e;
}

// Re c_0 + 2 Re sum_k c_k e^{2 pi i k phase}: row `row` of a table of Fourier coefficients.
double seriesValue(const Eigen::MatrixXcd& coefficients, int row, double phase) {
    std::complex<double> sum = 0;
    for (Eigen::Index k = 1; k < coefficients.cols(); ++k)
        sum += coefficients(row, k) * std::polar(1.0, 2 * portable::kPi * static_cast<double>(k) * phase);
    return coefficients(row, 0).real() + 2 * sum.real();
}

std::string styleName(int style) {
    return style < 0 ? synthesizer().model().neutral : synthesizer().model().styles[style];
}

// The demo corpus's 13 actors, one take each (about 1 s of CPU): where actors differ, what the
// 3-actor corpus does not show (flat stance feet; each style's trajectory against its mean cycle).
struct ActorsFixture {
    anechoic::testing::ParsedTrials trials = anechoic::testing::demoTrials(13, 1);
    AnalysisResult analysis = analyse(trials.inputs, anechoic::testing::quickAnalysisOptions());
    SynthesisModel model = buildSynthesisModel(analysis, trials.inputs);
};
const ActorsFixture& actors() {
    static const ActorsFixture f;
    return f;
}

// Mean over the style's samples of the separation's reconstruction of each DoF (dofs x N).
Eigen::MatrixXd meanReconstructedCycle(const std::string& style, const AnalysisResult& r = analysis()) {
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
    DatasetOptions options = anechoic::testing::quickAnalysisOptions().dataset;
    options.selection = CycleSelection::Mean;
    return buildDataset({input}, options);
}

// How much the planted foot slides in a walk (Y up), measured without the model: each foot's
// ankle, toe and their end sites; per frame the foot whose point is nearest the height that point
// has when planted (its 5th percentile over the walk) is the stance foot, and that point's
// horizontal speed is the slip. Median and 90th percentile over the frames, m/s.
struct FootSlip {
    double median = 0, p90 = 0;
};
FootSlip stanceFootSlip(const Motion& walk, bool positionsReplaceOffsets, double metresPerUnit) {
    const SkeletonTrack track =
        sampleSkeleton(walk, positionsReplaceOffsets ? PositionChannels::ReplaceOffset : PositionChannels::AddToOffset);
    const JointRoles roles = findJointRoles(walk);
    struct Point {
        int joint, site;
    };
    std::array<std::vector<Point>, 2> feet;
    for (int side = 0; side < 2; ++side)
        for (BodyRole role : {side ? BodyRole::AnkleR : BodyRole::AnkleL, side ? BodyRole::ToeR : BodyRole::ToeL}) {
            if (!roles.has(role)) continue;
            feet[side].push_back({roles[role], -1});
            for (std::size_t e = 0; e < walk.endSites.size(); ++e)
                if (walk.endSites[e].parent == roles[role]) feet[side].push_back({roles[role], static_cast<int>(e)});
        }
    const auto at = [&](const Point& p, int f) {
        Eigen::Vector3d x = track.position(f, p.joint);
        if (p.site >= 0) x += track.rotation(f, p.joint) * walk.endSites[p.site].offset;
        return x;
    };
    std::array<std::vector<double>, 2> planted;
    for (int side = 0; side < 2; ++side)
        for (const Point& p : feet[side]) {
            std::vector<double> h(track.frameCount);
            for (int f = 0; f < track.frameCount; ++f) h[f] = at(p, f).y();
            std::sort(h.begin(), h.end());
            planted[side].push_back(h[static_cast<std::size_t>(0.05 * (h.size() - 1))]);
        }
    std::vector<double> speeds;
    for (int f = 1; f + 1 < track.frameCount; ++f) {
        double best = 1e300;
        const Point* stance = nullptr;
        for (int side = 0; side < 2; ++side)
            for (std::size_t i = 0; i < feet[side].size(); ++i)
                if (at(feet[side][i], f).y() - planted[side][i] < best) {
                    best = at(feet[side][i], f).y() - planted[side][i];
                    stance = &feet[side][i];
                }
        const Eigen::Vector3d v = (at(*stance, f + 1) - at(*stance, f - 1)) / (2 * walk.frameTime);
        speeds.push_back(std::hypot(v.x(), v.z()) * metresPerUnit);
    }
    std::sort(speeds.begin(), speeds.end());
    return {speeds[speeds.size() / 2], speeds[static_cast<std::size_t>(0.9 * (speeds.size() - 1))]};
}

// Carrier travel from the poses at cycles 0 and 2, per cycle.
Eigen::Vector3d travelPerCycle(const Synthesizer& s, const Eigen::VectorXd& e) {
    const SynthesisModel& m = s.model();
    const BlendedStyle b = s.blend(e);
    Motion two = m.skeleton;
    two.frameCount = 2;
    two.frames.assign(2 * two.channelCount, 0.0);
    s.pose(b, 0.0, two.frame(0));
    s.pose(b, 2.0, two.frame(1));
    const SkeletonTrack track = sampleSkeleton(
        two, m.positionsReplaceOffsets ? PositionChannels::ReplaceOffset : PositionChannels::AddToOffset);
    return (track.position(1, m.translationJoint) - track.position(0, m.translationJoint)) / 2;
}

// Stance-foot slip of the walks of a few style vectors with ground contact (the default,
// following the feet), with the data's stride kept, and without ground contact (constant
// root speed); the travel per cycle; the lowest foot point on the ground.
void expectPlantedFeet(const Synthesizer& s, const std::vector<std::pair<std::string, Eigen::VectorXd>>& walks,
                       double metresPerUnit, double bound) {
    const SynthesisModel& m = s.model();
    ASSERT_TRUE(m.ground.available);
    ASSERT_FALSE(m.ground.keepDataStride);
    ASSERT_TRUE(m.ground.lockFeet);  // the default
    // The ground contact alone (free feet), then with the data's stride, then without it.
    SynthesisModel variant = freeFeet(m);
    const Synthesizer free(variant);
    variant.ground.keepDataStride = true;
    const Synthesizer dataStride(variant);
    variant.ground.available = false;
    const Synthesizer constantSpeed(variant);
    for (const auto& [name, e] : walks) {
        const FootSlip before =
            stanceFootSlip(constantSpeed.motion(e, 3, 120), m.positionsReplaceOffsets, metresPerUnit);
        const FootSlip kept = stanceFootSlip(dataStride.motion(e, 3, 120), m.positionsReplaceOffsets, metresPerUnit);
        const Motion walk = free.motion(e, 3, 120);
        const FootSlip after = stanceFootSlip(walk, m.positionsReplaceOffsets, metresPerUnit);
        const Eigen::Vector3d legs = free.stride(e), data = constantSpeed.stride(e);
        std::cout << "[ synthesis ] " << name << ": stance-foot slip median " << 100 * after.median << " cm/s (90% "
                  << 100 * after.p90 << "); keeping the data's stride " << 100 * kept.median << " cm/s (90% "
                  << 100 * kept.p90 << "); constant root speed " << 100 * before.median << " cm/s (90% "
                  << 100 * before.p90 << "); stride of the legs / data "
                  << std::hypot(legs.x(), legs.z()) / std::hypot(data.x(), data.z()) << "\n";
        EXPECT_LT(after.median, bound) << name;
        // A whole cycle travels exactly stride(e): the legs' stride, or the data's when kept.
        const Eigen::Vector3d travel = travelPerCycle(free, e), keptTravel = travelPerCycle(dataStride, e);
        EXPECT_NEAR((travel - legs).norm(), 0.0, 1e-9 * (1 + legs.norm())) << name;
        EXPECT_NEAR((travelPerCycle(s, e) - s.stride(e)).norm(), 0.0, 1e-9 * (1 + legs.norm())) << name;
        EXPECT_NEAR(keptTravel.x(), data.x(), 1e-9 * (1 + data.norm())) << name;
        EXPECT_NEAR(keptTravel.z(), data.z(), 1e-9 * (1 + data.norm())) << name;
        EXPECT_GT(std::hypot(legs.x(), legs.z()), 0.2 * m.ground.legLength) << name;
        // In every frame some foot point is at the height it has when planted.
        const SkeletonTrack frames = sampleSkeleton(
            walk, m.positionsReplaceOffsets ? PositionChannels::ReplaceOffset : PositionChannels::AddToOffset);
        double worst = 0;
        for (int f = 0; f < frames.frameCount; ++f) {
            double lowest = 1e300;
            for (const auto& foot : m.ground.feet)
                for (const FootPoint& p : foot) {
                    Eigen::Vector3d x = frames.position(f, p.joint);
                    if (p.endSite >= 0) x += frames.rotation(f, p.joint) * m.skeleton.endSites[p.endSite].offset;
                    lowest = std::min(lowest, x[m.ground.verticalAxis] - p.plantedHeight);
                }
            worst = std::max(worst, std::abs(lowest));
        }
        EXPECT_LT(worst, 0.01 * m.ground.legLength) << name;
        // Feet locked by the leg IK (the default): the stance foot's short slips (the 90th percentile) shrink.
        const FootSlip lockedSlip = stanceFootSlip(s.motion(e, 3, 120), m.positionsReplaceOffsets, metresPerUnit);
        std::cout << "[ synthesis ] " << name << ": feet locked: slip median " << 100 * lockedSlip.median
                  << " cm/s (90% " << 100 * lockedSlip.p90 << ")\n";
        EXPECT_LT(lockedSlip.median, bound) << name;
        EXPECT_LE(lockedSlip.p90, after.p90 + 0.01) << name;
    }
}

std::vector<std::pair<std::string, Eigen::VectorXd>> slipWalks(const SynthesisModel& m, const std::string& angry,
                                                               const std::string& sad) {
    return {{"neutral", styleValuesFrom(m, {})},
            {angry, styleValuesFrom(m, {{angry, 1.0}})},
            {sad, styleValuesFrom(m, {{sad, 1.0}})},
            {"blend", styleValuesFrom(m, {{angry, 0.5}, {sad, 0.4}})},
            {angry + " x2", styleValuesFrom(m, {{angry, 2.0}})}};
}

}  // namespace

TEST(Synthesis, ModelHoldsEveryStyleAndAppliesEveryFlexion) {
    const SynthesisModel& m = synthesizer().model();
    EXPECT_EQ(m.neutral, "neutral");
    EXPECT_EQ(m.styleCount(), 4);
    ASSERT_EQ(m.dofs.size(), 10u);
    for (const SynthesisDof& d : m.dofs) EXPECT_TRUE(d.applied) << d.dof.name();
    for (const StyleTables& tables : m.perStyle) EXPECT_GE(tables.cyclesAveraged, 6);
    EXPECT_EQ(m.referenceTrial, corpus().inputs[0].name);
}

TEST(Synthesis, OneHotReproducesTheStyleMeanReconstructedCycle) {
    const AnalysisResult& r = analysis();
    const int N = r.dataset.samples;
    // With free feet and with the feet locked, the default (issue #15, item 5: one-hot styles keep
    // VAF >= 0.95 on the exported walk; the lock's IK moves hip and knee off the model: fearful
    // 0.945 with the stance foot pinned at its planted height, 0.960 with the pin's quarter-band tolerance).
    const Synthesizer& locked = synthesizer();
    for (const Synthesizer* s : {&freeSynthesizer(), &locked})
        for (int style = -1; style < s->model().styleCount(); ++style) {
            const BlendedStyle b = s->blend(oneHot(style));
            const Eigen::MatrixXd expected = meanReconstructedCycle(styleName(style));
            // The model's trajectories (the style's fitted weights and delays, mean DoF means).
            Eigen::MatrixXd model(expected.rows(), N);
            for (int d = 0; d < model.rows(); ++d)
                for (int k = 0; k < N; ++k) model(d, k) = s->dofValue(b, d, static_cast<double>(k) / N);
            EXPECT_GE(vaf(expected, model), 0.95) << styleName(style);
            // The walk itself, measured by the pipeline on the exported BVH.
            const std::string name = "synth_" + styleName(style) + ".bvh";
            const Motion walk = readBvh(synthesisBvh(*s, oneHot(style), 4, 120), name);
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
            EXPECT_LE(std::abs(bestLag), N / 4) << styleName(style) << (s == &locked ? " locked" : "");
            EXPECT_GE(walkedVaf, 0.95) << styleName(style) << (s == &locked ? " locked" : "");
            std::cout << "[ synthesis ] " << styleName(style) << (s == &locked ? ", feet locked" : "") << ": VAF model "
                      << vaf(expected, model) << ", walked BVH " << walkedVaf << " (phase shift " << bestLag << " of "
                      << N << " samples)\n";
        }
}

// Each DoF of a one-hot style follows the style's mean cycle, not only the DoFs pooled: with the
// regression's mean weights (a_0 + C e_k) and the fitted delays, the 13 actors' knees missed it by
// 3.4-7.0° here, and the 195-walk demo's neutral knee swung to 77° against the recordings' 64°
// (sad's to 87°, and hyperextended by 16°), while the pooled VAF stayed above 0.99. With each
// style's fitted weights: 0.7-2.3°.
TEST(Synthesis, EachModelledDofFollowsTheStyleMeanCycle) {
    const ActorsFixture& f = actors();
    SynthesisModel regression = f.model;  // as model files written before the styles' own weights
    for (StyleTables& t : regression.perStyle) t.weights.resize(0);
    const Synthesizer fitted(f.model), before(std::move(regression));
    const int N = f.analysis.dataset.samples;
    for (int style = -1; style < fitted.model().styleCount(); ++style) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(fitted.model().styleCount());
        if (style >= 0) e[style] = 1;
        const std::string name = style < 0 ? fitted.model().neutral : fitted.model().styles[style];
        const Eigen::MatrixXd expected = meanReconstructedCycle(name, f.analysis);
        const auto largestDifference = [&](const Synthesizer& s, std::string& where) {
            const BlendedStyle b = s.blend(e);
            double worst = 0;
            for (int d = 0; d < expected.rows(); ++d)
                for (int k = 0; k < N; ++k) {
                    const double error = std::abs(s.dofValue(b, d, static_cast<double>(k) / N) - expected(d, k));
                    if (error > worst) {
                        worst = error;
                        where = s.model().dofs[d].dof.name();
                    }
                }
            return worst;
        };
        std::string now, then;
        const double worst = largestDifference(fitted, now), worstBefore = largestDifference(before, then);
        std::cout << "[ synthesis ] 13 actors, " << name << ": largest difference from the mean cycle " << worst
                  << " deg (" << now << "); with a_0 + C e_k " << worstBefore << " deg (" << then << ")\n";
        EXPECT_LT(worst, 3.0) << name << ", " << now;
    }
}

TEST(Synthesis, PosesCarryTheModelledFlexionsExactly) {
    const Synthesizer& s = freeSynthesizer();
    const SynthesisModel& m = s.model();
    const BlendedStyle b = s.blend(oneHot(1) * 1.5 - oneHot(3) * 0.5);
    Motion walk = s.motion(b.styleValues, 1, 60);
    const SkeletonTrack track = sampleSkeleton(
        walk, m.positionsReplaceOffsets ? PositionChannels::ReplaceOffset : PositionChannels::AddToOffset);
    for (int f = 0; f < walk.frameCount; ++f) {
        const double phase = f * walk.frameTime / b.cycleSeconds;
        for (int d = 0; d < static_cast<int>(m.dofs.size()); ++d) {
            const AngleJointFrames& fr = m.dofs[d].frames;
            const double measured = anglesBetweenFrames(
                m.dofs[d].dof.joint, track.rotation(f, fr.parentJoint).toRotationMatrix() * fr.parentLocal,
                track.rotation(f, fr.childJoint).toRotationMatrix() * fr.childLocal, fr.side)[0];
            const double target = s.flexionTarget(b, d, phase - std::floor(phase));
            EXPECT_NEAR(std::remainder(measured - target, 360.0), 0.0, 1e-6) << m.dofs[d].dof.name() << " frame " << f;
        }
    }
}

TEST(Synthesis, SynthesisedWalkGivesBackItsWeights) {
    const Synthesizer& s = freeSynthesizer();
    const AnalysisResult& r = analysis();
    SeparationOptions fit = anechoic::testing::quickAnalysisOptions().separation;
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
            for (int j = 0; j < r.separation.sources.count(); ++j)
                got[d * r.separation.sources.count() + j] = rows.weights(d, j);
        const double relative = (got - expected).norm() / expected.norm();
        EXPECT_LT(relative, 0.15) << styleName(style);
        EXPECT_GT(rows.vaf, 0.95) << styleName(style);
        std::cout << "[ synthesis ] " << styleName(style) << ": weights back within " << 100 * relative << "% (VAF "
                  << rows.vaf << ")\n";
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

// Weights, durations, the modelled trajectories and the position channels blend linearly; joint
// rotations blend as rotations (detail/rotation_blend.hpp).
TEST(Synthesis, BlendsAreLinearInTheStyleValues) {
    const Synthesizer& s = synthesizer();
    const SynthesisModel& m = s.model();
    const Eigen::VectorXd a = oneHot(0), b = oneHot(2) * 2.0 - oneHot(1);
    const BlendedStyle ba = s.blend(a), bb = s.blend(b), mid = s.blend(0.5 * (a + b));
    EXPECT_LT((mid.weights - 0.5 * (ba.weights + bb.weights)).norm(), 1e-12);
    EXPECT_NEAR(mid.cycleSeconds, 0.5 * (ba.cycleSeconds + bb.cycleSeconds), 1e-12);
    EXPECT_LT((mid.dofCoefficients - 0.5 * (ba.dofCoefficients + bb.dofCoefficients)).norm(), 1e-9);
    for (const Joint& joint : m.skeleton.joints)
        for (std::size_t c = 0; c < joint.channels.size(); ++c)
            if (!isRotation(joint.channels[c])) {
                const int column = joint.firstChannel + static_cast<int>(c);
                EXPECT_LT((mid.channelCoefficients.col(column) -
                           0.5 * (ba.channelCoefficients.col(column) + bb.channelCoefficients.col(column)))
                              .norm(),
                          1e-9)
                    << joint.name;
            }
}

// A one-hot style keeps its own channel cycles; half a style is the geodesic midpoint (slerp) of
// the neutral's and the style's rotation at every phase, for every joint.
TEST(Synthesis, RotationsBlendAsRotations) {
    const Synthesizer& s = synthesizer();
    const SynthesisModel& m = s.model();
    const BlendedStyle full = s.blend(oneHot(1)), half = s.blend(oneHot(1) * 0.5), neutral = s.blend(oneHot(-1));
    EXPECT_LT((full.channelCoefficients - m.perStyle[2].channelCycles.transpose()).norm(), 1e-9);
    const auto value = [](const BlendedStyle& blended, int column, double phase) {
        return seriesValue(blended.channelCoefficients.transpose(), column, phase);  // blends hold them transposed
    };
    double worst = 0;
    for (const Joint& joint : m.skeleton.joints) {
        EulerOrder order;
        std::array<int, 3> columns;
        if (!eulerChannels(joint, order, columns)) continue;
        for (int i = 0; i < 20; ++i) {
            const double phase = i / 20.0;
            const auto rotation = [&](const BlendedStyle& blended) {
                return eulerToQuaternion(
                    order, Eigen::Vector3d(value(blended, columns[0], phase), value(blended, columns[1], phase),
                                           value(blended, columns[2], phase)));
            };
            const Eigen::Quaterniond expected = rotation(neutral).slerp(0.5, rotation(full));
            worst = std::max(worst, rotation(half).angularDistance(expected));
        }
    }
    // The refit to the model's harmonics smooths the product of two cycles a little.
    EXPECT_LT(worst * 180 / portable::kPi, 0.5);
    std::cout << "[ synthesis ] half a style vs slerp: within " << worst * 180 / portable::kPi << " deg\n";
}

TEST(Synthesis, RefusesBadInput) {
    const Synthesizer& s = synthesizer();
    EXPECT_THROW(s.blend(Eigen::VectorXd::Zero(2)), std::invalid_argument);
    Eigen::VectorXd nan = oneHot(0);
    nan[0] = std::nan("");
    EXPECT_THROW(s.blend(nan), std::invalid_argument);
    EXPECT_THROW(s.motion(oneHot(0), 0, 60), std::invalid_argument);
    EXPECT_THROW(s.motion(oneHot(0), 1e9, 60), std::invalid_argument);
    // synthesisLimits(): the ranges the CLI and the page offer, their ends included.
    const SynthesisLimits walk = synthesisLimits();
    for (const auto& [cycles, fps] :
         {std::pair{walk.minCycles - 0.01, 60.0}, std::pair{walk.maxCycles + 0.01, 60.0},
          std::pair{4.0, walk.minFps - 0.01}, std::pair{4.0, walk.maxFps + 0.01}, std::pair{4.0, std::nan("")}})
        EXPECT_THROW(s.motion(oneHot(0), cycles, fps), std::invalid_argument)
            << cycles << " cycles at " << fps << " fps";
    EXPECT_EQ(s.motion(oneHot(0), walk.minCycles, walk.minFps).frameTime, 1 / walk.minFps);
    EXPECT_GT(s.motion(oneHot(0), walk.minCycles, walk.maxFps).frameCount, walk.maxFps * 0.5);
    try {
        s.motion(oneHot(0), 4, 300);
        ADD_FAILURE() << "300 fps accepted";
    } catch (const std::invalid_argument& error) {
        EXPECT_STREQ(error.what(), "synthesis: fps must be 10..240, not 300");
    }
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

TEST(Synthesis, StanceFootStaysPlanted) {
    const Synthesizer& s = synthesizer();
    const std::string name = "synth.bvh";
    const double metresPerUnit =
        datasetOf(readBvh(synthesisBvh(s, oneHot(-1), 4, 120), name), name).trials[0].gait.unitScale;
    expectPlantedFeet(s, slipWalks(s.model(), "angry", "sad"), metresPerUnit, 0.05);
}

// Stance feet are flat with the foot lock (issue #15): while a foot's ankle rests at its planted
// height, its toe points are down too. The ankle is not a modelled DoF; following the shank that the modelled
// hip and knee turn, the stance feet of the app's demo model (13 actors x 3 takes) stood on the
// heel with the toes 2-8 cm up (sad), and the 3 cm band saw no planted foot (slip 17.7 /
// 274 cm/s; now 0.2 / 2). Measured here on one take per actor (about 1 s of CPU).
TEST(Synthesis, StanceFootIsFlat) {
    // The corpus's 13 actors (the 3-actor corpus's model keeps the feet flat without it).
    const Synthesizer s(actors().model);
    ASSERT_TRUE(s.model().ground.lockFeet);  // the default
    const SynthesisModel& m = s.model();
    const double L = m.ground.legLength;
    for (int style = -1; style < m.styleCount(); ++style) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(m.styleCount());
        if (style >= 0) e[style] = 1;
        const std::string name = style < 0 ? m.neutral : m.styles[style];
        const Motion walk = s.motion(e, 3, 60);
        const SkeletonTrack frames = sampleSkeleton(walk, PositionChannels::AddToOffset);
        const auto clearance = [&](int f, const FootPoint& p) {
            Eigen::Vector3d x = frames.position(f, p.joint);
            if (p.endSite >= 0) x += frames.rotation(f, p.joint) * m.skeleton.endSites[p.endSite].offset;
            return x[m.ground.verticalAxis] - p.plantedHeight;
        };
        std::vector<double> toes;
        for (const auto& foot : m.ground.feet) {
            ASSERT_GE(foot.size(), 2u);
            ASSERT_EQ(foot[0].endSite, -1);  // the ankle joint first
            for (int f = 0; f < frames.frameCount; ++f) {
                if (std::abs(clearance(f, foot[0])) > 0.01 * L) continue;
                double lowest = 1e300;
                for (std::size_t p = 1; p < foot.size(); ++p) lowest = std::min(lowest, clearance(f, foot[p]));
                toes.push_back(lowest);
            }
        }
        ASSERT_GT(toes.size(), 20u) << name;
        std::sort(toes.begin(), toes.end());
        const double median = toes[toes.size() / 2];
        const PlausibilityReport report = plausibilityReport(s, e, walk);
        std::cout << "[ synthesis ] " << name << ": toes above their planted height with the ankle down: median "
                  << median / L << " leg lengths over " << toes.size() << " frames; slip "
                  << 100 * report.contact.slipMedian << " / " << 100 * report.contact.slip90 << " cm/s\n";
        // Before (the lock without the flat foot): see the printed figures of the commit.
        EXPECT_LT(median, 0.005 * L) << name;
        // Issue #15, item 5's slip targets, on the demo corpus's actors with the feet locked.
        EXPECT_LE(report.contact.slipMedian, 0.03) << name;
        EXPECT_LE(report.contact.slip90, 0.30) << name;
    }
}

// The viewer's cycle and its plausibility report (plausibility.hpp): the same points as
// pointPositions, and the report of that cycle walked three times is the report of a three-cycle
// walk at the same frame rate (frame k of both is at phase k / framesPerCycle).
TEST(Synthesis, ReportedCycleIsTheViewersCycleAndItsWalksReport) {
    const Synthesizer& s = synthesizer();
    const int framesPerCycle = 90;
    for (const Eigen::VectorXd& e : {oneHot(-1), oneHot(0), Eigen::VectorXd(0.5 * oneHot(0) + 0.5 * oneHot(3))}) {
        const ReportedCycle cycle = reportedCycle(s, e, framesPerCycle);
        const std::vector<double> points = s.pointPositions(e, framesPerCycle);
        ASSERT_EQ(cycle.points.size(), points.size());
        double worst = 0;
        for (std::size_t i = 0; i < points.size(); ++i) worst = std::max(worst, std::abs(cycle.points[i] - points[i]));
        EXPECT_LT(worst, 1e-9);
        const Motion walk = s.motion(e, 3, framesPerCycle / s.cycleSeconds(e));
        const PlausibilityReport full = plausibilityReport(s, e, walk);
        const PlausibilityReport& r = cycle.report;
        // (Medians of near-zero slips, e.g. 0.0024 against 0.0026 cm/s, differ by the sampling.)
        EXPECT_NEAR(r.contact.slipMedian, full.contact.slipMedian, 0.01 * full.contact.slipMedian + 1e-3);
        EXPECT_NEAR(r.contact.slip90, full.contact.slip90, 0.01 * full.contact.slip90 + 1e-6);
        EXPECT_NEAR(r.contact.balance, full.contact.balance, 0.02);
        EXPECT_NEAR(r.speed, full.speed, 1e-3 * full.speed);
        EXPECT_NEAR(r.stride, full.stride, 0.02 * full.stride);
        ASSERT_EQ(r.checks.size(), 8u);
        for (const PlausibilityCheck& c : r.checks) EXPECT_FALSE(c.reason.empty()) << c.name;
        std::cout << "[ synthesis ] report: " << gradeName(r.grade) << ": " << r.summary << "\n";
    }
}

TEST(SynthesisShared, BandaiStanceFootStaysPlanted) {
    if (!std::filesystem::exists(anechoic::testing::bandaiFolder()))
        GTEST_SKIP() << "shared data absent at " << anechoic::testing::bandaiFolder();
    const anechoic::testing::ParsedTrials bandai = anechoic::testing::bandaiTrials();
    const AnalysisResult r = analyse(bandai.inputs, anechoic::testing::quickAnalysisOptions());
    ASSERT_TRUE(r.emotionFitted) << r.emotionReason;
    const Synthesizer s(buildSynthesisModel(r, bandai.inputs));
    EXPECT_EQ(s.model().skeleton.joints[s.model().translationJoint].name, "Hips");  // below the dummy joint_Root
    const std::string name = "synth.bvh";
    const double metresPerUnit = datasetOf(readBvh(synthesisBvh(s, styleValuesFrom(s.model(), {}), 4, 120), name), name)
                                     .trials[0]
                                     .gait.unitScale;
    expectPlantedFeet(s, slipWalks(s.model(), "angry", "sad"), metresPerUnit, 0.05);
    // Issue #15, item 5, by default (feet locked), by the issue's own measure (plausibility.hpp, the
    // three.js measure to 0.0015 cm/s) on 6 cycles at 60 fps: the vectors within [0, 1].
    const Synthesizer& locked = s;
    const std::vector<std::vector<std::pair<std::string, double>>> vectors = {
        {}, {{"angry", 1.0}}, {{"old", 1.0}}, {{"angry", 0.5}, {"sad", 0.5}}, {{"proud", 0.5}, {"old", 0.5}}};
    for (const auto& v : vectors) {
        const Eigen::VectorXd e = styleValuesFrom(locked.model(), v);
        const GroundContactMeasure c = plausibilityReport(locked, e, locked.motion(e, 6, 60)).contact;
        std::string name = v.empty() ? "neutral" : "";
        for (const auto& [style, x] : v) name += style + " " + std::to_string(x) + " ";
        std::cout << "[ synthesis ] Bandai locked " << name << ": slip " << 100 * c.slipMedian << " / "
                  << 100 * c.slip90 << " cm/s, penetration " << 100 * c.penetration << " cm, balance " << c.balance
                  << "\n";
        EXPECT_LE(c.slipMedian, 0.03) << name;
        EXPECT_LE(c.slip90, 0.30) << name;
        EXPECT_LE(c.penetration, 0.01) << name;
        EXPECT_GE(c.balance, 0.8) << name;
    }
    // Doubled slow styles: their stance feet stood on the ankle with the toes rising up to 40° while the
    // swing foot skimmed the floor as the lower foot (this model: 90th percentile 132 and 147 cm/s,
    // balance 0.73 and 0.90); the lock keeps the toes down (FootLock.StanceToesStayDownOnceDown). The
    // median of old 2 stays above the target on this quick fit (4.2 cm/s; 2.8 on the CLI's model).
    for (const char* style : {"old", "sad"}) {
        const Eigen::VectorXd e = styleValuesFrom(locked.model(), {{style, 2.0}});
        const GroundContactMeasure c = plausibilityReport(locked, e, locked.motion(e, 6, 60)).contact;
        std::cout << "[ synthesis ] Bandai locked " << style << " 2: slip " << 100 * c.slipMedian << " / "
                  << 100 * c.slip90 << " cm/s, penetration " << 100 * c.penetration << " cm, balance " << c.balance
                  << "\n";
        EXPECT_LE(c.slip90, 0.30) << style;
        EXPECT_LE(c.penetration, 0.01) << style;
        EXPECT_GE(c.balance, 0.8) << style;
    }
}

TEST(Synthesis, MeanSkeletonAveragesTheTrialsOffsetsAndWalks) {
    SynthesisOptions options;
    options.meanSkeleton = true;
    const Synthesizer mean(buildSynthesisModel(analysis(), corpus().inputs, options));
    const SynthesisModel& m = mean.model();
    EXPECT_EQ(synthesizer().model().skeletonTrials, 0);
    ASSERT_EQ(m.skeletonTrials, static_cast<int>(corpus().inputs.size()));  // every demo trial has the same layout
    // The offsets are the average over the trials; names and hierarchy are the reference's.
    const Motion& reference = *corpus().inputs[0].motion;
    double spread = 0;
    for (std::size_t j = 0; j < reference.joints.size(); ++j) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const TrialInput& t : corpus().inputs) sum += t.motion->joints[j].offset;
        EXPECT_LT((m.skeleton.joints[j].offset - sum / corpus().inputs.size()).norm(), 1e-9)
            << reference.joints[j].name;
        EXPECT_EQ(m.skeleton.joints[j].name, reference.joints[j].name);
        EXPECT_EQ(m.skeleton.joints[j].parent, reference.joints[j].parent);
        spread = std::max(spread, (m.skeleton.joints[j].offset - reference.joints[j].offset).norm());
    }
    EXPECT_GT(spread, 0.1);  // the demo's actors differ in size: the mean is not the reference
    for (std::size_t e = 0; e < reference.endSites.size(); ++e) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const TrialInput& t : corpus().inputs) sum += t.motion->endSites[e].offset;
        EXPECT_LT((m.skeleton.endSites[e].offset - sum / corpus().inputs.size()).norm(), 1e-9);
    }
    // An exported walk on it parses, has the mean offsets, and walks: cycles found, the speed of
    // the stride, the stance foot planted.
    const Eigen::VectorXd e = styleValuesFrom(m, {{"angry", 0.6}});
    const std::string name = "mean.bvh";
    const Motion walk = readBvh(synthesisBvh(mean, e, 5, 120), name);
    for (std::size_t j = 0; j < walk.joints.size(); ++j)
        EXPECT_LT((walk.joints[j].offset - m.skeleton.joints[j].offset).norm(), 1e-6);
    const Dataset measured = datasetOf(walk, name);
    const GaitAnalysis& gait = measured.trials[0].gait;
    ASSERT_TRUE(gait.usable) << gait.reason;
    EXPECT_NEAR(gait.cycleDuration, mean.cycleSeconds(e), 0.03 * mean.cycleSeconds(e));
    const Eigen::Vector3d stride = mean.stride(e);
    EXPECT_NEAR(gait.speed, std::hypot(stride.x(), stride.z()) * gait.unitScale / mean.cycleSeconds(e),
                0.05 * gait.speed);
    EXPECT_LT(stanceFootSlip(walk, m.positionsReplaceOffsets, gait.unitScale).median, 0.05);
}

// The plausibility readout's data range (issue #15, item 3) is the spread of the recorded cycles,
// not one mean per style: per style, the lowest and highest of the kept cycles' horizontal pelvis
// travel and speed as the gait analysis measured them (GaitCycle::speed, duration), brought to the
// model's body by the leg lengths, like the model's stride.
TEST(Synthesis, DataRangeIsTheRecordedCyclesSpread) {
    const SynthesisModel& m = synthesizer().model();
    const double modelMetres = inferUnitScale(m.ground.legLength);
    for (int style = -1; style < m.styleCount(); ++style) {
        double strideLow = 1e300, strideHigh = 0, speedLow = 1e300, speedHigh = 0;
        for (std::size_t t = 0; t < analysis().dataset.trials.size(); ++t) {
            const TrialSummary& trial = analysis().dataset.trials[t];
            if (!trial.usable || trial.label.style != styleName(style)) continue;
            const SkeletonTrack track = sampleSkeleton(*corpus().inputs[t].motion);
            double leg = 0;
            for (int f = 0; f < track.frameCount; ++f)
                for (int side = 0; side < 2; ++side) {
                    const auto p = [&](BodyRole r) {
                        return track.position(f, trial.roles[roleAt(static_cast<int>(r) + side)]);
                    };
                    leg += ((p(BodyRole::KneeL) - p(BodyRole::HipL)).norm() +
                            (p(BodyRole::AnkleL) - p(BodyRole::KneeL)).norm()) /
                           (2.0 * track.frameCount);
                }
            // m/s of this trial -> m/s of the model's body.
            const double toModel = m.ground.legLength / leg * modelMetres / trial.gait.unitScale;
            for (int ci : trial.gait.keptCycleIndices()) {
                const GaitCycle& c = trial.gait.cycles[ci];
                strideLow = std::min(strideLow, c.speed * c.duration * toModel);
                strideHigh = std::max(strideHigh, c.speed * c.duration * toModel);
                speedLow = std::min(speedLow, c.speed * toModel);
                speedHigh = std::max(speedHigh, c.speed * toModel);
            }
        }
        const StyleTables& t = m.perStyle[style + 1];
        EXPECT_NEAR(t.strideRange[0] * modelMetres, strideLow, 0.005 * strideLow) << styleName(style);
        EXPECT_NEAR(t.strideRange[1] * modelMetres, strideHigh, 0.005 * strideHigh) << styleName(style);
        EXPECT_NEAR(t.speedRange[0] * modelMetres, speedLow, 0.005 * speedLow) << styleName(style);
        EXPECT_NEAR(t.speedRange[1] * modelMetres, speedHigh, 0.005 * speedHigh) << styleName(style);
        // The readout's range of a one-hot walk is that style's spread.
        const PlausibilityReport r = reportedCycle(synthesizer(), oneHot(style), 60).report;
        EXPECT_NEAR(r.dataStrideLow, strideLow, 0.005 * strideLow) << styleName(style);
        EXPECT_NEAR(r.dataSpeedHigh, speedHigh, 0.005 * speedHigh) << styleName(style);
        EXPECT_GT(strideHigh - strideLow, 0.01) << styleName(style);  // 6 trials of 3 actors: a real spread
        std::cout << "[ synthesis ] " << styleName(style) << ": recorded stride " << strideLow << "-" << strideHigh
                  << " m, speed " << speedLow << "-" << speedHigh << " m/s\n";
    }
}

// The readout's range of motion (issue #15, item 4) is the recordings', not the styles' means:
// each joint's rotation vector about its mean pose over the kept cycles' frames of the BVH files
// and the styles' mean cycles, computed here from the frames directly, is SynthesisModel::jointRange.
// It is wider than the means', and at weights within [0, 1] (every one-hot style and 50/50 pair)
// no joint leaves it; a joint turned beyond it is named.
TEST(Synthesis, JointRangeIsTheRecordedFrames) {
    const SynthesisModel& m = synthesizer().model();
    const std::vector<Joint>& joints = m.skeleton.joints;
    ASSERT_EQ(m.jointRange.rows(), static_cast<Eigen::Index>(joints.size()));
    // The reference: the mean rotation of the neutral mean cycle, as the model defines it.
    std::vector<Eigen::Quaterniond> reference(joints.size());
    std::vector<std::vector<double>> phases(64, std::vector<double>(m.channelCount()));
    for (int i = 0; i < 64; ++i)
        for (int c = 0; c < m.channelCount(); ++c) phases[i][c] = seriesValue(m.perStyle[0].channelCycles, c, i / 64.0);
    for (std::size_t j = 0; j < joints.size(); ++j) {
        Eigen::Vector4d sum = Eigen::Vector4d::Zero();
        for (const std::vector<double>& frame : phases) {
            const Eigen::Quaterniond q = localRotation(joints[j], frame.data());
            sum += (q.dot(localRotation(joints[j], phases[0].data())) < 0 ? -1.0 : 1.0) * q.coeffs();
        }
        reference[j].coeffs() = sum.normalized();
    }
    const auto about = [&](std::size_t j, const double* frame) {
        Eigen::Quaterniond q = reference[j].conjugate() * localRotation(joints[j], frame);
        if (q.w() < 0) q.coeffs() = -q.coeffs();
        const Eigen::AngleAxisd aa(q);
        return Eigen::Vector3d(aa.axis() * aa.angle() * 180 / portable::kPi);
    };
    Eigen::MatrixXd range(joints.size(), 6);
    range.leftCols(3).setConstant(1e300);
    range.rightCols(3).setConstant(-1e300);
    for (std::size_t t = 0; t < analysis().dataset.trials.size(); ++t) {
        const TrialSummary& trial = analysis().dataset.trials[t];
        if (!trial.usable) continue;
        const Motion& motion = *corpus().inputs[t].motion;
        for (int ci : trial.gait.keptCycleIndices())
            for (int f = trial.gait.cycles[ci].startFrame; f <= trial.gait.cycles[ci].endFrame; ++f) {
                const double* frame = motion.frame(trial.gait.loopPeriod > 0 ? f % trial.gait.loopPeriod : f);
                for (std::size_t j = 1; j < joints.size(); ++j) {
                    range.row(j).head(3) = range.row(j).head(3).cwiseMin(about(j, frame).transpose());
                    range.row(j).tail(3) = range.row(j).tail(3).cwiseMax(about(j, frame).transpose());
                }
            }
    }
    int checked = 0, widerThanMeans = 0;
    for (std::size_t j = 1; j < joints.size(); ++j) {  // below the root, which carries the heading
        if (joints[j].channels.empty()) continue;
        for (int a = 0; a < 3; ++a) {
            double meanLow = 1e300, meanHigh = -1e300;
            for (const StyleTables& style : m.perStyle)
                for (int i = 0; i < 64; ++i) {
                    std::vector<double> frame(m.channelCount());
                    for (int c = 0; c < m.channelCount(); ++c) frame[c] = seriesValue(style.channelCycles, c, i / 64.0);
                    meanLow = std::min(meanLow, about(j, frame.data())[a]);
                    meanHigh = std::max(meanHigh, about(j, frame.data())[a]);
                }
            EXPECT_NEAR(m.jointRange(j, a), std::min(range(j, a), meanLow), 1e-6) << joints[j].name << " " << a;
            EXPECT_NEAR(m.jointRange(j, 3 + a), std::max(range(j, 3 + a), meanHigh), 1e-6)
                << joints[j].name << " " << a;
            if (range(j, 3 + a) - range(j, a) > meanHigh - meanLow + 1) ++widerThanMeans;
            ++checked;
        }
    }
    EXPECT_GT(checked, 20);
    EXPECT_GT(widerThanMeans, checked / 4);  // 3 actors: their peaks differ from the means'
    for (int a = -1; a < m.styleCount(); ++a)
        for (int b = a; b < m.styleCount(); ++b) {
            const Eigen::VectorXd e = b == a ? oneHot(a) : Eigen::VectorXd(0.5 * (oneHot(a) + oneHot(b)));
            const PlausibilityReport r = reportedCycle(synthesizer(), e, 60).report;
            EXPECT_TRUE(r.rangeOfRecordings);
            for (const RangeExcursion& x : r.outsideRange)
                ADD_FAILURE() << e.transpose() << ": " << x.joint << " about " << x.axis << " reaches " << x.value
                              << " deg against " << x.low << ".." << x.high;
        }
    // A joint turned far beyond the recordings is named, with its axis.
    SynthesisModel narrow = m;
    const int knee = analysis().dataset.trials[0].roles[roleAt(static_cast<int>(BodyRole::KneeL))];
    narrow.jointRange.row(knee) << -0.5, -0.5, -0.5, 0.5, 0.5, 0.5;
    const PlausibilityReport r = reportedCycle(Synthesizer(narrow), oneHot(-1), 60).report;
    ASSERT_FALSE(r.outsideRange.empty());
    EXPECT_EQ(r.outsideRange.front().joint, joints[knee].name);
    EXPECT_GT(r.outsideRange.front().beyond, 10);
    // A model file written before the range: the styles' mean cycles stand for it, and the report says so.
    SynthesisModel old = m;
    old.jointRange.resize(0, 6);
    const PlausibilityReport fromMeans = reportedCycle(Synthesizer(old), oneHot(0), 60).report;
    EXPECT_FALSE(fromMeans.rangeOfRecordings);
    EXPECT_NE(fromMeans.checks.back().reason.find("the range of the styles' mean cycles"), std::string::npos)
        << fromMeans.checks.back().reason;
}
