// The demo corpus through the project's own stages (joint roles, joint angles, gait cycles):
// the roles are found by name, the measured angles equal the generator's ground truth, and
// the gait-cycle stage finds the cycles the generator made.
#include "anatomy.hpp"
#include "bvh.hpp"
#include "demo_corpus.hpp"
#include "gait_cycles.hpp"
#include "joint_roles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace anechoic;

namespace {

// Right heel strikes the generator made: the right leg's phase crosses a whole number.
std::vector<int> rightHeelStrikes(const GaitParameters& p, const GeneratedWalk& w) {
    std::vector<int> strikes;
    for (std::size_t f = 1; f < w.progress.size(); ++f)
        if (std::floor(p.startPhase + w.progress[f]) > std::floor(p.startPhase + w.progress[f - 1]))
            strikes.push_back(static_cast<int>(f));
    return strikes;
}

struct Stages {
    Motion motion;
    JointRoles roles;
    SkeletonTrack track;
    JointAngles angles;
    GaitAnalysis gait;
};

Stages runStages(const DemoFile& file) {
    Stages s;
    s.motion = readBvh(file.text, file.name);
    s.roles = findJointRoles(s.motion);
    s.track = sampleSkeleton(s.motion);
    s.angles = computeJointAngles(s.motion, s.track, s.roles, file.name);
    s.gait = analyseGait(s.track, s.roles, s.angles);
    return s;
}

double rmsDifference(const JointAngles& angles, AngleJoint joint, const GeneratedWalk& w, int designedColumn,
                     double sign) {
    double sum = 0, mean = 0;
    const int n = static_cast<int>(w.angles.size());
    // The stages' zero may differ from the generator's by a constant (their neutral directions):
    // compare the curves after removing each one's mean.
    for (int f = 0; f < n; ++f)
        mean += (angles.at(f, joint, AngleComponent::Flexion) - sign * w.angles[f][designedColumn]) / n;
    for (int f = 0; f < n; ++f) {
        const double d = angles.at(f, joint, AngleComponent::Flexion) - sign * w.angles[f][designedColumn] - mean;
        sum += d * d;
    }
    return std::sqrt(sum / n);
}

}  // namespace

TEST(DemoGaitAngles, GaitCycleStageFindsTheGeneratedCycles) {
    const DemoCorpusOptions options;
    int files = 0, exact = 0, contacts = 0, onTime = 0, durationOk = 0, kept = 0, candidates = 0;
    for (const DemoTrialId& id : demoCorpusLayout(options)) {
        const GaitParameters p = demoGaitParameters(options, id);
        const GeneratedWalk walk = generateWalk(p);
        const DemoFile file{demoFileName(id), writeBvh(walk.motion, kDemoBvhPrecision)};
        const Stages s = runStages(file);
        for (BodyRole role : {BodyRole::Pelvis, BodyRole::KneeL, BodyRole::KneeR, BodyRole::AnkleL, BodyRole::ElbowR})
            EXPECT_EQ(s.roles.source[static_cast<int>(role)], RoleSource::Name) << file.name << " " << roleName(role);
        ASSERT_TRUE(s.gait.usable) << file.name << ": " << s.gait.reason;
        EXPECT_NEAR(s.gait.unitScale, 0.01, 1e-9) << file.name;  // centimetres
        durationOk += std::fabs(s.gait.cycleDuration - p.cycleSeconds) < 0.15 * p.cycleSeconds;
        // The whole cycles between generated right heel strikes (a file that starts in right
        // stance may give one more, from its first frames).
        const std::vector<int> strikes = rightHeelStrikes(p, walk);
        const int expected = static_cast<int>(strikes.size()) - 1;
        const int found = static_cast<int>(s.gait.cycles.size());
        EXPECT_GE(s.gait.keptCycles, 1) << file.name;
        kept += s.gait.keptCycles;
        candidates += found;
        if (found == expected || found == expected + 1) ++exact;
        // Contacts within 8 frames (0.13 s) of a generated heel strike: the stage detects a
        // contact by the foot's height and speed, not by the heel.
        for (const GaitCycle& cycle : s.gait.cycles) {
            if (cycle.startFrame < 8) continue;  // a contact already under way at the start
            int nearest = 1 << 20;
            for (int strike : strikes) nearest = std::min(nearest, std::abs(strike - cycle.startFrame));
            ++contacts;
            onTime += nearest <= 8;
        }
        ++files;
    }
    EXPECT_EQ(files, 195);
    // Every demo walk alternates its feet and travels: the walking checks drop none of the
    // 690 cycles of 699 candidates kept before they existed (the rest by duration).
    EXPECT_EQ(kept, 690);
    EXPECT_EQ(candidates, 699);
    // Measured: 194 of 195 files exact, 678 of 678 contacts on time, 195 median cycle
    // durations within 15 % of the generated one. The miss is an edge effect of a slow (sad)
    // walk: a heel strike in the first frame, or in the last frames, cannot be seen as an onset.
    std::printf("exact %d of %d files, %d of %d contacts on time, %d durations within 15 %%\n", exact, files, onTime,
                contacts, durationOk);
    EXPECT_GE(exact, 193) << "files whose cycle count matches the generated heel strikes";
    EXPECT_GE(durationOk, 190) << "files whose median cycle duration is the generated one";
    EXPECT_GE(onTime, 0.99 * contacts) << onTime << " of " << contacts << " contacts near a generated heel strike";
}

TEST(DemoGaitAngles, MeasuredFlexionAnglesEqualTheDesignedOnes) {
    const DemoCorpusOptions options;
    for (const DemoTrialId id :
         {DemoTrialId{1, Emotion::Neutral, 1}, DemoTrialId{4, Emotion::Sad, 2}, DemoTrialId{9, Emotion::Angry, 3}}) {
        const GeneratedWalk walk = generateDemoWalk(options, id);
        const Stages s = runStages({demoFileName(id), writeBvh(walk.motion, kDemoBvhPrecision)});
        auto designed = [](int angle, int side) { return 2 * angle + side; };
        const std::string name = demoFileName(id);
        EXPECT_LT(rmsDifference(s.angles, AngleJoint::KneeL, walk, designed(kKneeFlexion, kLeft), 1), 1.0) << name;
        EXPECT_LT(rmsDifference(s.angles, AngleJoint::KneeR, walk, designed(kKneeFlexion, kRight), 1), 1.0) << name;
        EXPECT_LT(rmsDifference(s.angles, AngleJoint::HipL, walk, designed(kHipFlexion, kLeft), 1), 1.5) << name;
        EXPECT_LT(rmsDifference(s.angles, AngleJoint::ShoulderR, walk, designed(kShoulderFlexion, kRight), 1), 1.5)
            << name;
        EXPECT_LT(rmsDifference(s.angles, AngleJoint::ElbowL, walk, designed(kElbowFlexion, kLeft), 1), 1.5) << name;
    }
}
