// Gait cycles: a synthetic walker with known contacts, period and speed; the hip-flexion
// fallback on a treadmill; looping clips; and every real walk in the shared data.
#include "anatomy.hpp"
#include "bvh.hpp"
#include "dataset.hpp"
#include "gait_cycles.hpp"
#include "joint_roles.hpp"
#include "portable_math.hpp"
#include "synthetic_walker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

using namespace anechoic;

namespace {

GaitAnalysis gaitOf(const Motion& m, const GaitOptions& options = {}) {
    const JointRoles roles = findJointRoles(m);
    const SkeletonTrack track = sampleSkeleton(m);
    return analyseGait(track, roles, computeJointAngles(m, track, roles, "test"), options);
}

}  // namespace

TEST(Gait, SyntheticWalkerCyclesDurationSpeedAndPhase) {
    synthetic::Walk walk;  // 1 s cycles, 1.2 m/s, right strikes at 0.3 + k s
    const Motion m = synthetic::makeWalk(6.0, walk);
    const GaitAnalysis g = gaitOf(m);
    ASSERT_TRUE(g.usable) << g.reason;
    EXPECT_EQ(g.method, CycleMethod::FootContacts);
    EXPECT_DOUBLE_EQ(g.unitScale, 0.01);  // 84 cm legs: centimetres
    // Strikes at 0.3, 1.3, ..., 5.3 s = frames 9, 39, ..., 159: five full cycles.
    ASSERT_EQ(g.rightContacts.size(), 6u);
    for (std::size_t k = 0; k < g.rightContacts.size(); ++k)
        EXPECT_NEAR(g.rightContacts[k], 9 + 30 * static_cast<int>(k), 1);
    EXPECT_EQ(g.keptCycles, 5);
    EXPECT_NEAR(g.cycleDuration, 1.0, 1e-9);
    EXPECT_NEAR(g.cadence, 120.0, 1e-6);
    EXPECT_NEAR(g.speed, 1.2, 1e-9);
    for (const GaitCycle& c : g.cycles) EXPECT_NEAR(c.otherContactPhase, 0.5, 0.05);
}

TEST(Gait, UnitScaleOverrideChangesSpeedOnly) {
    GaitOptions options;
    options.unitScale = 0.02;
    const GaitAnalysis g = gaitOf(synthetic::makeWalk(4.0), options);
    ASSERT_TRUE(g.usable) << g.reason;
    EXPECT_FALSE(g.unitScaleInferred);
    EXPECT_NEAR(g.speed, 2.4, 1e-9);
    EXPECT_NEAR(g.cycleDuration, 1.0, 1e-9);
}

TEST(Gait, InfersCommonUnitsFromLegLength) {
    EXPECT_DOUBLE_EQ(inferUnitScale(84), 0.01);
    EXPECT_DOUBLE_EQ(inferUnitScale(0.9), 1.0);
    EXPECT_DOUBLE_EQ(inferUnitScale(840), 0.001);
    EXPECT_DOUBLE_EQ(inferUnitScale(33), 0.0254);
    EXPECT_NEAR(inferUnitScale(15), 0.056, 1e-12);  // no common unit: body-size estimate
}

TEST(Gait, TreadmillWalkFallsBackToHipFlexionPeriod) {
    synthetic::Walk walk;
    walk.treadmill = true;  // feet never still: no contacts by speed
    const GaitAnalysis g = gaitOf(synthetic::makeWalk(6.0, walk));
    ASSERT_TRUE(g.usable) << g.reason;
    EXPECT_EQ(g.method, CycleMethod::HipFlexionPeriod);
    EXPECT_GE(g.keptCycles, 4);
    EXPECT_NEAR(g.cycleDuration, 1.0, 1.0 / 30 + 1e-9);
    EXPECT_NEAR(g.speed, 0.0, 1e-9);
}

TEST(Gait, StandingStillIsUnusableWithAReason) {
    const Motion m = synthetic::makeMotion(90, [](int) { return synthetic::ModelPose(); });
    const GaitAnalysis g = gaitOf(m);
    EXPECT_FALSE(g.usable);
    EXPECT_NE(g.reason.find("no full gait cycle"), std::string::npos) << g.reason;
}

TEST(Gait, OneLoopingCycleIsUsedOnlyWhenAllowed) {
    // Exactly one cycle, last frame = first frame (period 30 frames).
    synthetic::Walk walk;
    walk.speed = 120;
    const Motion m = synthetic::makeWalk(1.0, walk);
    const GaitAnalysis strict = gaitOf(m);
    EXPECT_FALSE(strict.usable);
    EXPECT_NE(strict.reason.find("looping"), std::string::npos) << strict.reason;
    GaitOptions options;
    options.useLoopingClips = true;
    const GaitAnalysis loops = gaitOf(m, options);
    ASSERT_TRUE(loops.usable) << loops.reason;
    EXPECT_EQ(loops.method, CycleMethod::LoopingClip);
    EXPECT_EQ(loops.loopPeriod, 30);
    EXPECT_NEAR(loops.cycleDuration, 1.0, 1e-9);
    EXPECT_NEAR(loops.speed, 1.2, 1e-9);
}

TEST(Gait, CycleFarFromTheMedianIsDropped) {
    // Five 1 s cycles, then the walker slows to 1.6 s cycles for one cycle only.
    synthetic::Walk fast;
    synthetic::Encoding e;
    const auto pose = [&](int f) {
        const double t = f * e.frameTime;
        if (t < 4.3) return synthetic::walkerPose(t, fast);
        synthetic::Walk slow;
        slow.period = 1.6;
        slow.speed = 75;  // same stride
        slow.strikeOffset = 4.3;
        synthetic::ModelPose p = synthetic::walkerPose(t, slow);
        p.root.z() += fast.speed * 4.3 - slow.speed * 4.3;
        return p;
    };
    const GaitAnalysis g = gaitOf(synthetic::makeMotion(static_cast<int>(5.95 / e.frameTime), pose, e));
    ASSERT_TRUE(g.usable) << g.reason;
    ASSERT_GE(g.cycles.size(), 5u);
    const GaitCycle& last = g.cycles.back();
    EXPECT_FALSE(last.kept);
    EXPECT_NE(last.rejection.find("median"), std::string::npos) << last.rejection;
    EXPECT_EQ(g.keptCycles, static_cast<int>(g.cycles.size()) - 1);
}

TEST(Gait, JumpingJacksAreNotAWalk) {
    // Both feet land together every 0.57 s (210 jumps a minute), drifting at 0.037 m/s: by
    // contacts alone these are five-plus "cycles"; none is walking.
    const synthetic::JumpingJacks jacks;
    synthetic::Encoding e;
    const Motion m = synthetic::makeMotion(
        static_cast<int>(5.0 / e.frameTime), [&](int f) { return synthetic::jumpingJacksPose(f * e.frameTime, jacks); },
        e);
    const GaitAnalysis g = gaitOf(m);
    ASSERT_GE(g.rightContacts.size(), 6u);
    ASSERT_GE(g.leftContacts.size(), 6u);
    EXPECT_FALSE(g.usable);
    EXPECT_EQ(g.keptCycles, 0);
    ASSERT_FALSE(g.cycles.empty());
    for (const GaitCycle& c : g.cycles) {
        EXPECT_FALSE(c.kept);
        EXPECT_NE(c.rejection.find("the feet do not alternate"), std::string::npos) << c.rejection;
        EXPECT_LT(std::min(c.otherContactPhase, 1 - c.otherContactPhase), 0.1);
    }
    EXPECT_NE(g.reason.find("not walking: the feet do not alternate"), std::string::npos) << g.reason;
    EXPECT_NE(g.reason.find("jumping"), std::string::npos) << g.reason;
}

TEST(Gait, OneAndAHalfCycleWalkIsCutAtTheLeftFoot) {
    // 1.5 s of walking with 1 s cycles: the right foot lands once (0.6 s), the left twice
    // (0.1 and 1.1 s), so only the left foot delimits a full cycle.
    synthetic::Walk walk;
    walk.strikeOffset = 0.6;
    const Motion shortWalk = synthetic::makeWalk(1.5, walk);
    const GaitAnalysis g = gaitOf(shortWalk);
    ASSERT_TRUE(g.usable) << g.reason;
    EXPECT_EQ(g.rightContacts.size(), 1u);
    EXPECT_EQ(g.cycleFoot, Foot::Left);
    ASSERT_EQ(g.keptCycles, 1);
    const GaitCycle& c = g.cycles[g.keptCycleIndices()[0]];
    EXPECT_EQ(c.startFoot, Foot::Left);
    EXPECT_NEAR(c.startFrame, 3, 1);
    EXPECT_NEAR(c.duration, 1.0, 1.0 / 30 + 1e-9);
    EXPECT_NEAR(c.otherContactPhase, 0.5, 0.05);
    EXPECT_NEAR(c.alignPhase, c.otherContactPhase, 1e-12);
    EXPECT_NEAR(g.speed, 1.2, 0.05);
    EXPECT_FALSE(g.notes.empty());

    // Its time-normalised cycle starts at the right foot's contact, like a long walk's.
    DatasetOptions options;
    options.selection = CycleSelection::Middle;
    options.dofs = parseDegreesOfFreedom("hip_l, hip_r, knee_l, knee_r");
    TrialSummary shortSummary, longSummary;
    const std::vector<Eigen::MatrixXd> a =
        normalisedSamples(shortWalk, findJointRoles(shortWalk), options, shortSummary);
    const Motion longWalk = synthetic::makeWalk(6.0);
    const std::vector<Eigen::MatrixXd> b = normalisedSamples(longWalk, findJointRoles(longWalk), options, longSummary);
    ASSERT_TRUE(shortSummary.usable) << shortSummary.reason;
    ASSERT_TRUE(longSummary.usable) << longSummary.reason;
    ASSERT_EQ(a.size(), 1u);
    ASSERT_EQ(b.size(), 1u);
    // Up to the contact detection's frame (1/30 of the cycle) the two agree; unrotated, the
    // left-foot cycle would differ by the whole swing of the hips.
    const double range = b[0].row(1).maxCoeff() - b[0].row(1).minCoeff();
    EXPECT_GT(range, 20.0);
    EXPECT_LT((a[0] - b[0]).cwiseAbs().maxCoeff(), 0.25 * range);
    EXPECT_LT((a[0] - b[0]).cwiseAbs().mean(), 0.05 * range);
}

// ---- real walks ---------------------------------------------------------------------------

namespace {

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> realWalks() {
    const std::string dir = ANECHOIC_SHARED_DATA;
    std::vector<std::string> files;
    for (const char* style : {"active", "angry", "childish", "chimpira", "feminine", "giant", "happy", "masculinity",
                              "musical", "normal", "not-confident", "old", "proud", "sad", "tired"})
        for (const char* take : {"001", "002"})
            files.push_back(dir + "/bandai-d1-walk/dataset-1_walk_" + style + "_" + take + ".bvh");
    files.erase(std::remove(files.begin(), files.end(), dir + "/bandai-d1-walk/dataset-1_walk_normal_002.bvh"),
                files.end());
    files.push_back(dir + "/bvh-edge/real/mixed_eol__cmu_walk_120fps__bvh-matlab_walk.bvh");
    files.push_back(dir + "/bvh-edge/real/mixed_rot_orders_XYZ_YXZ__animated_drawings_fair1_zombie.bvh");
    files.push_back(dir + "/bvh-edge/real/6ch_all_joints__24fps__walk-cycle_creativeinquiry.bvh");
    return files;
}

// The knee's peak bend as the plain 3-D angle between thigh (hip to knee) and shank (knee to
// ankle) joint positions, averaged over the kept cycles: a measure independent of the anatomical
// frames and projections of anatomy.hpp, to tell a wrong flexion from a knee that really bends far.
double kneePeak3d(const Motion& motion, const GaitAnalysis& gait, bool left) {
    const SkeletonTrack track = sampleSkeleton(motion);
    const JointRoles roles = findJointRoles(motion);
    const int hip = roles[left ? BodyRole::HipL : BodyRole::HipR],
              knee = roles[left ? BodyRole::KneeL : BodyRole::KneeR],
              ankle = roles[left ? BodyRole::AnkleL : BodyRole::AnkleR];
    double sum = 0;
    int cycles = 0;
    for (const GaitCycle& c : gait.cycles) {
        if (!c.kept) continue;
        double peak = 0;
        for (int f = c.startFrame; f <= c.endFrame; ++f) {
            const int frame = gait.loopPeriod > 0 ? f % gait.loopPeriod : f;
            const Eigen::Vector3d thigh = track.position(frame, knee) - track.position(frame, hip);
            const Eigen::Vector3d shank = track.position(frame, ankle) - track.position(frame, knee);
            peak = std::max(
                peak, std::acos(std::clamp(thigh.normalized().dot(shank.normalized()), -1.0, 1.0)) / portable::kDegree);
        }
        sum += peak;
        ++cycles;
    }
    return sum / cycles;
}

bool sharedDataPresent() {
    return std::ifstream(std::string(ANECHOIC_SHARED_DATA) + "/bandai-d1-walk/dataset-1_walk_normal_001.bvh").good();
}

}  // namespace

TEST(GaitRealData, EveryRealWalkHasPlausibleCyclesAndAngles) {
    if (!sharedDataPresent()) GTEST_SKIP() << "shared data not found at " << ANECHOIC_SHARED_DATA;
    int kneesBeyond80 = 0;
    for (const std::string& path : realWalks()) {
        SCOPED_TRACE(path);
        const Motion motion = readBvh(readText(path), path);
        DatasetOptions options;
        options.selection = CycleSelection::Mean;
        options.gait.useLoopingClips = true;  // the CreativeInquiry clip is one looping cycle
        options.dofs = parseDegreesOfFreedom("hip_l, hip_r, knee_l, knee_r");
        TrialSummary summary;
        summary.name = path;
        const std::vector<Eigen::MatrixXd> samples =
            normalisedSamples(motion, findJointRoles(motion), options, summary);
        ASSERT_TRUE(summary.usable) << summary.reason;
        ASSERT_EQ(samples.size(), 1u);
        const Eigen::MatrixXd& mean = samples[0];  // rows hip_l, hip_r, knee_l, knee_r
        EXPECT_GE(summary.gait.keptCycles, 1);
        EXPECT_GT(summary.gait.cycleDuration, 0.6);
        EXPECT_LT(summary.gait.cycleDuration, 2.5);
        EXPECT_GT(summary.gait.speed, 0.2);
        EXPECT_LT(summary.gait.speed, 2.5);
        for (int side = 0; side < 2; ++side) {
            const double kneePeak = mean.row(2 + side).maxCoeff();
            const double independent = kneePeak3d(motion, summary.gait, side == 0);
            // Knee: peak flexion in swing, 40..80 deg, and never more than the joint positions
            // show (the mean cycle's peak is at most the mean of the cycles' peaks). Two stylised
            // Bandai walks (feminine_002, not-confident_002: 150 steps/min) bend their knees
            // beyond 80 deg in the joint positions themselves; there the flexion must agree with them.
            EXPECT_GT(kneePeak, 40.0);
            EXPECT_LE(kneePeak, independent + 3.0);
            if (independent <= 80.0) {
                EXPECT_LT(kneePeak, 80.0);
            } else {
                EXPECT_NEAR(kneePeak, independent, 3.0);
                ++kneesBeyond80;
            }
            // Hip: a range of 15..65 deg within -35..60 deg.
            const double hipRange = mean.row(side).maxCoeff() - mean.row(side).minCoeff();
            EXPECT_GT(hipRange, 15.0);
            EXPECT_LT(hipRange, 65.0);
            EXPECT_GT(mean.row(side).minCoeff(), -35.0);
            EXPECT_LT(mean.row(side).maxCoeff(), 60.0);
        }
        // Left and right about half a cycle apart: the circular lag of best match between
        // the two hips' mean cycles.
        const int n = static_cast<int>(mean.cols());
        int bestLag = 0;
        double best = -1e300;
        for (int lag = 0; lag < n; ++lag) {
            double sum = 0;
            for (int t = 0; t < n; ++t)
                sum += (mean(0, t) - mean.row(0).mean()) * (mean(1, (t + lag) % n) - mean.row(1).mean());
            if (sum > best) {
                best = sum;
                bestLag = lag;
            }
        }
        EXPECT_NEAR(bestLag, n / 2, n / 8);
        if (summary.gait.method == CycleMethod::FootContacts) {
            std::vector<double> phases;
            for (const GaitCycle& c : summary.gait.cycles)
                if (c.kept && c.otherContactPhase >= 0) phases.push_back(c.otherContactPhase);
            ASSERT_FALSE(phases.empty());
            std::sort(phases.begin(), phases.end());
            EXPECT_NEAR(phases[phases.size() / 2], 0.5, 0.1);
        }
    }
    EXPECT_EQ(kneesBeyond80, 3) << "feminine_002 left, not-confident_002 both knees";
}

TEST(GaitRealData, BandaiNormal002IsUnusableWithItsReason) {
    if (!sharedDataPresent()) GTEST_SKIP() << "shared data not found at " << ANECHOIC_SHARED_DATA;
    const std::string path = std::string(ANECHOIC_SHARED_DATA) + "/bandai-d1-walk/dataset-1_walk_normal_002.bvh";
    const GaitAnalysis g = gaitOf(readBvh(readText(path), path));
    EXPECT_FALSE(g.usable);
    EXPECT_EQ(g.keptCycles, 0);
    EXPECT_NE(g.reason.find("no full gait cycle"), std::string::npos) << g.reason;
    EXPECT_NE(g.reason.find("1 right-foot contact"), std::string::npos) << g.reason;
}
