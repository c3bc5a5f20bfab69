// Point-light stimuli on a small demo-corpus model: each manipulation's defining property, exactly
// (positions are integers on the 1e-4 file-unit grid, so "equal" means equal), the timing, the dot
// sets, the screen scale in px and degrees, and SHA-256 against the FIPS 180-4 examples.
#include "analysis.hpp"
#include "portable_math.hpp"
#include "sha256.hpp"
#include "stimulus.hpp"
#include "synthesis.hpp"

#include "trial_sets.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

using namespace anechoic;

namespace {

const Synthesizer& synthesizer() {
    static const anechoic::testing::ParsedTrials corpus = anechoic::testing::demoTrials(2, 1);
    static const AnalysisResult analysis = analyse(corpus.inputs, anechoic::testing::quickAnalysisOptions());
    static const Synthesizer s(buildSynthesisModel(analysis, corpus.inputs));
    return s;
}

StimulusSpec baseSpec() {
    StimulusSpec s;
    s.duration = 1.5;
    s.durationUnit = DurationUnit::Seconds;
    s.fps = 30;
    s.style = {{"angry", 0.5}};
    return s;
}

// n * p(k) - sum_k p(k): the trajectory minus its mean, scaled by n so that it stays an integer.
std::vector<std::int64_t> centred(const Stimulus& st, int dot, int axis) {
    std::int64_t sum = 0;
    for (int k = 0; k < st.frameCount; ++k) sum += st.at(k, dot, axis);
    std::vector<std::int64_t> out;
    for (int k = 0; k < st.frameCount; ++k) out.push_back(st.frameCount * st.at(k, dot, axis) - sum);
    return out;
}

double mean(const Stimulus& st, int dot, int axis) {
    double sum = 0;
    for (int k = 0; k < st.frameCount; ++k) sum += static_cast<double>(st.at(k, dot, axis));
    return sum / st.frameCount;
}

}  // namespace

TEST(Sha256, FipsExamples) {
    EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    EXPECT_EQ(sha256Hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(StimulusDots, JohanssonTrojeAllAndCustomSets) {
    std::vector<std::string> labels;
    StimulusSpec s = baseSpec();
    s.dotSet = DotSet::Johansson13;
    EXPECT_EQ(stimulusDotJoints(synthesizer().model(), s, labels).size(), 13u);
    EXPECT_EQ(labels.front(), "head");
    s.dotSet = DotSet::Troje15;
    const std::vector<int> troje = stimulusDotJoints(synthesizer().model(), s, labels);
    EXPECT_EQ(troje.size(), 15u);
    EXPECT_EQ(std::set<int>(troje.begin(), troje.end()).size(), 15u) << "15 distinct joints";
    s.dotSet = DotSet::AllJoints;
    EXPECT_GT(stimulusDotJoints(synthesizer().model(), s, labels).size(), 15u);
    s.dotSet = DotSet::Custom;
    s.customDots = {"knee_l", "ankle_l"};
    EXPECT_EQ(stimulusDotJoints(synthesizer().model(), s, labels), std::vector<int>({troje[11], troje[13]}));
    s.customDots = {"knee_l", "kneecap"};
    EXPECT_THROW(stimulusDotJoints(synthesizer().model(), s, labels), std::invalid_argument);
}

TEST(StimulusTiming, ExactFrameCountAndTimes) {
    StimulusSpec s = baseSpec();
    const Stimulus st = computeStimulus(synthesizer(), s);
    EXPECT_EQ(st.frameCount, 45);  // 1.5 s x 30 fps
    EXPECT_EQ(st.position.size(), 45u * 15 * 3);
    s.durationUnit = DurationUnit::Cycles;
    s.duration = 2;
    s.speed = 1.25;
    const Stimulus cycles = computeStimulus(synthesizer(), s);
    EXPECT_EQ(cycles.frameCount, static_cast<int>(std::nearbyint(2 * cycles.cycleSeconds / 1.25 * 30)));
    const std::string csv = stimulusCsv(st, "s001", s);
    EXPECT_EQ(csv.rfind("# anechoic-lab stimulus s001: 45 frames at 30.000000 fps", 0), 0u);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2 + 45 * 15);
    EXPECT_NE(csv.find("\n44,1.466666667,14,walker,ankle_r,0,"), std::string::npos) << "frame 44 at 44/30 s";
    s.fps = 1000;
    s.durationUnit = DurationUnit::Seconds;
    s.duration = 200;
    EXPECT_THROW(computeStimulus(synthesizer(), s), std::invalid_argument) << "200000 frames > the limit";
}

TEST(StimulusManipulation, InversionNegatesTheVerticalAxisMirroringTheLateral) {
    StimulusSpec s = baseSpec();
    const Stimulus plain = computeStimulus(synthesizer(), s);
    s.inverted = true;
    const Stimulus inverted = computeStimulus(synthesizer(), s);
    s.inverted = false;
    s.mirrored = true;
    const Stimulus mirrored = computeStimulus(synthesizer(), s);
    for (int k = 0; k < plain.frameCount; ++k)
        for (int d = 0; d < plain.dotCount(); ++d) {
            ASSERT_EQ(inverted.at(k, d, 1), -plain.at(k, d, 1));
            ASSERT_EQ(inverted.at(k, d, 0), plain.at(k, d, 0));
            ASSERT_EQ(inverted.at(k, d, 2), plain.at(k, d, 2));
            ASSERT_EQ(mirrored.at(k, d, 0), -plain.at(k, d, 0));
            ASSERT_EQ(mirrored.at(k, d, 1), plain.at(k, d, 1));
        }
    // On screen (side view, orthographic), the head is near the top upright and near the bottom inverted.
    EXPECT_LT(plain.screen[1], 360 / kScreenGrid);
    EXPECT_GT(inverted.screen[1], 360 / kScreenGrid);
}

TEST(StimulusManipulation, SpatialScramblingKeepsEachDotsLocalMotionExactly) {
    StimulusSpec s = baseSpec();
    const Stimulus plain = computeStimulus(synthesizer(), s);
    s.spatialScramble = true;
    const Stimulus scrambled = computeStimulus(synthesizer(), s);
    int moved = 0;
    for (int d = 0; d < plain.dotCount(); ++d)
        for (int a = 0; a < 3; ++a) {
            EXPECT_EQ(centred(scrambled, d, a), centred(plain, d, a)) << "dot " << d << " axis " << a;
            const double m = mean(scrambled, d, a);
            EXPECT_GE(m, plain.boxMin[a] - 0.5);
            EXPECT_LE(m, plain.boxMax[a] + 0.5);
            moved += std::fabs(m - mean(plain, d, a)) > 1 / kPositionGrid;  // more than 1 file unit
        }
    EXPECT_GT(moved, 30) << "most of the 45 dot means move";
    s.seed = 2;
    const Stimulus other = computeStimulus(synthesizer(), s);
    EXPECT_NE(other.position, scrambled.position) << "another seed, another scramble";
    s.seed = 1;
    EXPECT_EQ(computeStimulus(synthesizer(), s).position, scrambled.position) << "same seed, same stimulus";
}

TEST(StimulusManipulation, PhaseScramblingShiftsEachDotByItsOwnPhase) {
    StimulusSpec s = baseSpec();
    s.phaseScramble = true;
    const Stimulus scrambled = computeStimulus(synthesizer(), s);
    std::set<double> phases;
    for (const StimulusDot& dot : scrambled.dots) {
        EXPECT_GE(dot.phase, 0.0);
        EXPECT_LT(dot.phase, 1.0);
        phases.insert(dot.phase);
    }
    EXPECT_EQ(phases.size(), 15u);
    // Dot d equals the unscrambled walk started at phase φ_d, up to a constant (the centring) and
    // the grid's rounding (one step either side).
    for (int d = 0; d < scrambled.dotCount(); ++d) {
        StimulusSpec shifted = baseSpec();
        shifted.startPhase = scrambled.dots[d].phase;
        const Stimulus reference = computeStimulus(synthesizer(), shifted);
        for (int a = 0; a < 3; ++a) {
            std::int64_t low = INT64_MAX, high = INT64_MIN;
            for (int k = 0; k < scrambled.frameCount; ++k) {
                const std::int64_t diff = scrambled.at(k, d, a) - reference.at(k, d, a);
                low = std::min(low, diff);
                high = std::max(high, diff);
            }
            EXPECT_LE(high - low, 2) << "dot " << d << " axis " << a;
        }
    }
}

TEST(StimulusManipulation, LimitedLifetimeDotsLiveExactlyTheirFramesOnALimb) {
    StimulusSpec s = baseSpec();
    const Stimulus walker = computeStimulus(synthesizer(), s);
    s.lifetimeDots = 8;
    s.lifetimeFrames = 6;
    const Stimulus st = computeStimulus(synthesizer(), s);
    ASSERT_EQ(st.dotCount(), 8);
    EXPECT_EQ(st.segmentLabels.size(), 8u);  // upper arms, forearms, thighs, shanks
    for (int d = 0; d < 8; ++d) {
        int start = 0;
        for (int k = 1; k <= st.frameCount; ++k) {
            const std::size_t cell = static_cast<std::size_t>(k) * 8 + d, previous = cell - 8;
            const bool ends = k == st.frameCount || st.life[cell] != st.life[previous];
            if (k < st.frameCount && !ends) {
                ASSERT_EQ(st.segment[cell], st.segment[previous]);
                ASSERT_EQ(st.along[cell], st.along[previous]);
            }
            if (!ends) continue;
            if (k < st.frameCount) {
                ASSERT_EQ(st.life[cell], st.life[previous] + 1);
            }
            const int length = k - start;
            if (start > 0 && k < st.frameCount) {
                EXPECT_EQ(length, 6) << "dot " << d << " life from frame " << start;
            }
            EXPECT_LE(length, 6);
            EXPECT_GE(length, 1);
            start = k;
        }
    }
    // Each dot sits on its segment between the two joint dots of the walker (Troje 15 order).
    const std::vector<std::pair<int, int>> ends = {{2, 4},  {4, 6},   {3, 5},   {5, 7},
                                                   {9, 11}, {11, 13}, {10, 12}, {12, 14}};
    for (int k = 0; k < st.frameCount; ++k)
        for (int d = 0; d < 8; ++d) {
            const std::size_t cell = static_cast<std::size_t>(k) * 8 + d;
            const auto [a, b] = ends[st.segment[cell]];
            for (int c = 0; c < 3; ++c) {
                const std::int64_t pa = walker.at(k, a, c), pb = walker.at(k, b, c);
                ASSERT_EQ(st.at(k, d, c), pa + static_cast<std::int64_t>(std::nearbyint(st.along[cell] * (pb - pa))));
            }
        }
}

TEST(StimulusManipulation, NoiseDotsCountRegionAndMotion) {
    StimulusSpec s = baseSpec();
    s.noiseDots = 40;
    s.noisePhase = false;
    s.noiseRegion = {{2, 1, 2}};
    const Stimulus st = computeStimulus(synthesizer(), s);
    const Stimulus plain = computeStimulus(synthesizer(), baseSpec());
    ASSERT_EQ(st.dotCount(), 15 + 40);
    for (int d = 0; d < 15; ++d) EXPECT_EQ(st.dots[d].kind, DotKind::Walker);
    std::set<int> sources;
    for (int d = 15; d < st.dotCount(); ++d) {
        ASSERT_EQ(st.dots[d].kind, DotKind::Noise);
        sources.insert(st.dots[d].source);
        for (int a = 0; a < 3; ++a) {
            const double mid = 0.5 * (plain.boxMin[a] + plain.boxMax[a]);
            const double half = 0.5 * (plain.boxMax[a] - plain.boxMin[a]) * s.noiseRegion[a];
            EXPECT_LE(std::fabs(mean(st, d, a) - mid), half + 0.5) << "noise dot " << d << " axis " << a;
            EXPECT_EQ(centred(st, d, a), centred(plain, st.dots[d].source, a)) << "moves like its walker dot";
        }
    }
    EXPECT_GT(sources.size(), 8u);
    // The walker's own dots are untouched by the noise.
    for (int k = 0; k < st.frameCount; ++k)
        for (int d = 0; d < 15; ++d)
            for (int a = 0; a < 3; ++a) ASSERT_EQ(st.at(k, d, a), plain.at(k, d, a));
    s.noisePhase = true;
    const Stimulus phased = computeStimulus(synthesizer(), s);
    for (int d = 15; d < phased.dotCount(); ++d)
        for (int a = 0; a < 3; ++a)
            EXPECT_LE(std::fabs(mean(phased, d, a) - 0.5 * (plain.boxMin[a] + plain.boxMax[a])),
                      0.5 * (plain.boxMax[a] - plain.boxMin[a]) * s.noiseRegion[a] + 0.5);
}

TEST(StimulusDisplay, WalkerHeightInPixelsAndDegreesAndTheCamera) {
    StimulusSpec s = baseSpec();
    s.walkerHeight = 300;
    auto screenHeight = [](const Stimulus& st) {
        std::int64_t low = INT64_MAX, high = INT64_MIN;
        for (std::size_t cell = 0; cell < st.screen.size() / 2; ++cell) {
            low = std::min(low, st.screen[cell * 2 + 1]);
            high = std::max(high, st.screen[cell * 2 + 1]);
        }
        return static_cast<double>(high - low) * kScreenGrid;
    };
    EXPECT_NEAR(screenHeight(computeStimulus(synthesizer(), s)), 300, 1e-3);
    s.walkerHeightUnit = SizeUnit::Degrees;
    s.walkerHeight = 10;  // 10 deg at 57 cm, 37.8 px/cm: 2 * 57 * tan(5 deg) * 37.8 = 377.0 px
    const Stimulus deg = computeStimulus(synthesizer(), s);
    EXPECT_NEAR(deg.walkerHeightPx, 2 * 57 * std::tan(5 * portable::kDegree) * 37.8, 1e-9);
    EXPECT_NEAR(screenHeight(deg), deg.walkerHeightPx, 1e-3);
    // Frontal (azimuth 0) vs side view (90): the side view shows the forward axis across the screen.
    s = baseSpec();
    s.azimuthDeg = 0;
    const Stimulus front = computeStimulus(synthesizer(), s);
    const std::int64_t px = static_cast<std::int64_t>(1 / kScreenGrid);
    const double scale = 400.0 / static_cast<double>(front.boxMax[1] - front.boxMin[1]);
    EXPECT_NEAR((front.screen[4] - 640 * px) * kScreenGrid, scale * front.at(0, 2, 0), 1e-3)
        << "x left = right of screen";
    s.projection = Projection::Perspective;
    const Stimulus persp = computeStimulus(synthesizer(), s);
    EXPECT_NE(persp.screen, front.screen);
    s.fieldOfViewDeg = 170;
    s.walkerHeight = 50000;
    EXPECT_THROW(computeStimulus(synthesizer(), s), std::invalid_argument) << "dots behind the camera";
}

TEST(StimulusDisplay, TranslatingWalkerTravelsForwardTreadmillStaysInPlace) {
    StimulusSpec s = baseSpec();
    const Stimulus treadmill = computeStimulus(synthesizer(), s);
    s.translating = true;
    const Stimulus travelling = computeStimulus(synthesizer(), s);
    const int last = travelling.frameCount - 1;
    const double travelled = static_cast<double>(travelling.at(last, 8, 2) - travelling.at(0, 8, 2)) * kPositionGrid;
    const double inPlace = static_cast<double>(treadmill.at(last, 8, 2) - treadmill.at(0, 8, 2)) * kPositionGrid;
    EXPECT_GT(travelled, 50) << "the pelvis moves forward (cm) over 1.5 s";
    EXPECT_LT(std::fabs(inPlace), 10);
}

TEST(StimulusDots, FoundFromRolesOnTheBandaiLayout) {
    if (!std::filesystem::exists(anechoic::testing::bandaiFolder()))
        GTEST_SKIP() << "shared data absent at " << anechoic::testing::bandaiFolder();
    const anechoic::testing::ParsedTrials bandai = anechoic::testing::bandaiTrials();
    ASSERT_FALSE(bandai.motions.empty());
    SynthesisModel model;  // the dot sets need only the skeleton
    model.skeleton = *bandai.motions[0];
    std::vector<std::string> labels;
    StimulusSpec s;
    for (DotSet set : {DotSet::Johansson13, DotSet::Troje15}) {
        s.dotSet = set;
        const std::vector<int> joints = stimulusDotJoints(model, s, labels);
        EXPECT_EQ(std::set<int>(joints.begin(), joints.end()).size(), set == DotSet::Troje15 ? 15u : 13u);
        for (int j : joints) EXPECT_NE(model.skeleton.joints[j].name, "joint_Root") << "no dot on the dummy root";
    }
}

// The mannequin: its joints are the dots' joints (the same grid positions, with the same travel,
// mirroring and inversion), and the view and projection matrices the page builds its three.js
// camera from reproduce the core's screen coordinates.
TEST(StimulusMannequin, BodyJointsAreTheDotsAndTheMatricesProjectThem) {
    for (const Projection projection : {Projection::Perspective, Projection::Orthographic}) {
        StimulusSpec s = baseSpec();
        s.display = StimulusDisplay::Mannequin;
        s.projection = projection;
        s.inverted = s.mirrored = s.translating = true;
        s.azimuthDeg = 60;
        s.elevationDeg = 20;
        s.facingDeg = 30;
        const Stimulus st = computeStimulus(synthesizer(), s);
        const StimulusBody& body = st.body;
        const std::size_t B = body.jointNames.size();
        ASSERT_GT(B, 15u);
        ASSERT_EQ(body.parents.size(), B);
        ASSERT_EQ(body.position.size(), static_cast<std::size_t>(st.frameCount) * B * 3);
        ASSERT_EQ(body.dotJoint.size(), static_cast<std::size_t>(st.dotCount()));
        EXPECT_EQ(std::count(body.parents.begin(), body.parents.end(), -1), 1) << "one root: the carrier";
        const StimulusView v = stimulusView(st, s);
        EXPECT_GT(v.nearPlane, 0);
        double worst = 0;
        for (int k = 0; k < st.frameCount; ++k) {
            for (int d = 0; d < st.dotCount(); ++d) {
                const int j = body.dotJoint[d];
                ASSERT_GE(j, 0);
                for (int a = 0; a < 3; ++a)
                    ASSERT_EQ(body.position[(static_cast<std::size_t>(k) * B + j) * 3 + a], st.at(k, d, a))
                        << "frame " << k << " dot " << d;
                double p[4] = {0, 0, 0, 1}, e[4] = {0, 0, 0, 0}, clip[4] = {0, 0, 0, 0};
                for (int a = 0; a < 3; ++a) p[a] = static_cast<double>(st.at(k, d, a)) * kPositionGrid;
                for (int r = 0; r < 4; ++r)
                    for (int c = 0; c < 4; ++c) e[r] += v.view[c * 4 + r] * p[c];
                for (int r = 0; r < 4; ++r)
                    for (int c = 0; c < 4; ++c) clip[r] += v.projection[c * 4 + r] * e[c];
                const double x = (clip[0] / clip[3] + 1) / 2 * s.width, y = (1 - clip[1] / clip[3]) / 2 * s.height;
                const std::size_t cell = (static_cast<std::size_t>(k) * st.dotCount() + d) * 2;
                worst = std::max({worst, std::fabs(x - st.screen[cell] * kScreenGrid),
                                  std::fabs(y - st.screen[cell + 1] * kScreenGrid)});
                EXPECT_LT(std::fabs(clip[2] / clip[3]), 1.0) << "between the near and far planes";
            }
        }
        EXPECT_LT(worst, 1e-3) << "px";  // the screen grid is 1e-4 px
        // The CSV is the dots' (a manifest of a mannequin stimulus names the same coordinates).
        StimulusSpec dots = s;
        dots.display = StimulusDisplay::Dots;
        const Stimulus plain = computeStimulus(synthesizer(), dots);
        EXPECT_EQ(stimulusCsv(plain, "s", dots), stimulusCsv(st, "s", s));
        EXPECT_TRUE(plain.body.position.empty());
    }
}

TEST(StimulusMannequin, RefusesTheDotOnlyManipulations) {
    auto refusal = [](void (*set)(StimulusSpec&)) -> std::string {
        StimulusSpec s = baseSpec();
        s.display = StimulusDisplay::Mannequin;
        set(s);
        try {
            computeStimulus(synthesizer(), s);
        } catch (const std::invalid_argument& error) {
            return error.what();
        }
        return "";
    };
    for (auto set :
         {+[](StimulusSpec& s) { s.spatialScramble = true; }, +[](StimulusSpec& s) { s.phaseScramble = true; },
          +[](StimulusSpec& s) { s.lifetimeDots = 6, s.lifetimeFrames = 4; },
          +[](StimulusSpec& s) { s.noiseDots = 5; }})
        EXPECT_NE(refusal(set).find("display: the mannequin shows the walker's body"), std::string::npos)
            << refusal(set);
    EXPECT_EQ(refusal(+[](StimulusSpec& s) { s.inverted = s.mirrored = true; }), "") << "body manipulations apply";
}
