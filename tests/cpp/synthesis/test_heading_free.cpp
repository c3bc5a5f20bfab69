// Heading-free, body-relative model building (issue #15, item 6): copies of demo walks turned by
// 180 and 90 degrees about the vertical and scaled as other "actors" are, mixed with the
// originals, give the model the originals give (the same mean cycle of every channel and the same
// stride per style); a cycle that does not travel takes its heading from the hip line.
#include "analysis.hpp"
#include "detail/heading.hpp"
#include "euler.hpp"
#include "flexion_setting.hpp"
#include "joint_roles.hpp"
#include "portable_math.hpp"
#include "synthesis.hpp"

#include "trial_sets.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

using namespace anechoic;

namespace {

constexpr double kDegrees = portable::kPi / 180.0;

// The walk turned by `degrees` about +Y (its root's positions and rotation) and scaled by
// `scale` (every offset, end site and position channel), as a recording of another actor heading
// elsewhere would be. The demo skeleton's root carries the body.
Motion turnedAndScaled(const Motion& walk, double degrees, double scale) {
    Motion out = walk;
    for (Joint& joint : out.joints) joint.offset *= scale;
    for (EndSite& site : out.endSites) site.offset *= scale;
    const Joint& root = out.joints[0];
    EulerOrder order;
    std::array<int, 3> columns;
    if (!eulerChannels(root, order, columns)) throw std::logic_error("demo root without three rotation channels");
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(degrees * kDegrees, Eigen::Vector3d::UnitY()));
    for (int f = 0; f < out.frameCount; ++f) {
        double* frame = out.frame(f);
        for (const Joint& joint : out.joints)
            for (std::size_t c = 0; c < joint.channels.size(); ++c)
                if (!isRotation(joint.channels[c])) frame[joint.firstChannel + c] *= scale;
        Eigen::Vector3d p, angles;
        for (std::size_t c = 0; c < root.channels.size(); ++c)
            if (!isRotation(root.channels[c])) p[channelAxis(root.channels[c])] = frame[root.firstChannel + c];
        p = turn * p;
        for (std::size_t c = 0; c < root.channels.size(); ++c)
            if (!isRotation(root.channels[c])) frame[root.firstChannel + c] = p[channelAxis(root.channels[c])];
        for (int k = 0; k < 3; ++k) angles[k] = frame[columns[k]];
        angles = quaternionToEuler(turn * eulerToQuaternion(order, angles), order);
        for (int k = 0; k < 3; ++k) frame[columns[k]] = angles[k];
    }
    return out;
}

struct Corpus {
    std::vector<std::unique_ptr<Motion>> motions;
    std::vector<TrialInput> inputs;
    void add(const std::string& name, Motion motion) {
        motions.push_back(std::make_unique<Motion>(std::move(motion)));
        TrialInput input;
        input.name = name;
        input.motion = motions.back().get();
        inputs.push_back(input);
    }
};

const anechoic::testing::ParsedTrials& originals() {
    static const anechoic::testing::ParsedTrials c = anechoic::testing::demoTrials(2, 1);
    return c;
}

SynthesisModel modelOf(const std::vector<TrialInput>& inputs) {
    return buildSynthesisModel(analyse(inputs, anechoic::testing::quickAnalysisOptions()), inputs);
}

// Largest |difference| between two styles' tables of every channel, relative to the channel's size.
double largestCycleDifference(const StyleTables& a, const StyleTables& b) {
    double worst = 0;
    for (Eigen::Index c = 0; c < a.channelCycles.rows(); ++c) {
        const double size = std::max(1.0, a.channelCycles.row(c).cwiseAbs().maxCoeff());
        worst = std::max(worst, (a.channelCycles.row(c) - b.channelCycles.row(c)).cwiseAbs().maxCoeff() / size);
    }
    return worst;
}

}  // namespace

TEST(HeadingFree, TurnedAndScaledActorsLeaveEveryStylesMeanCyclesUnchanged) {
    const SynthesisModel alone = modelOf(originals().inputs);
    Corpus mixed;
    for (const TrialInput& t : originals().inputs) mixed.add(t.name, *t.motion);
    // Two more "actors" per trial: turned round (0.85 x the size) and turned sideways (1.15 x).
    for (const TrialInput& t : originals().inputs) {
        // a01_angry_1.bvh -> b01_angry_1.bvh, c01_angry_1.bvh: the same style, other actors.
        mixed.add("b" + t.name.substr(1), turnedAndScaled(*t.motion, 180, 0.85));
        mixed.add("c" + t.name.substr(1), turnedAndScaled(*t.motion, 90, 1.15));
    }
    const SynthesisModel model = modelOf(mixed.inputs);
    ASSERT_EQ(model.referenceTrial, alone.referenceTrial);
    ASSERT_EQ(model.perStyle.size(), alone.perStyle.size());
    for (std::size_t s = 0; s < model.perStyle.size(); ++s) {
        const StyleTables& a = alone.perStyle[s];
        const StyleTables& b = model.perStyle[s];
        EXPECT_EQ(b.cyclesAveraged, 3 * a.cyclesAveraged) << "style " << s;
        EXPECT_LT(largestCycleDifference(a, b), 1e-6) << "style " << s;
        EXPECT_LT((a.channelDisplacement - b.channelDisplacement).cwiseAbs().maxCoeff(), 1e-6 * model.ground.legLength)
            << "style " << s;
        EXPECT_NEAR(a.cycleSeconds, b.cycleSeconds, 1e-12) << "style " << s;
    }
}

TEST(HeadingFree, ACycleOnTheSpotTakesItsHeadingFromTheHipLine) {
    const Motion& walk = *originals().inputs[0].motion;
    const JointRoles roles = findJointRoles(walk);
    Motion onTheSpot = walk;
    const Joint& root = onTheSpot.joints[0];
    for (int f = 0; f < onTheSpot.frameCount; ++f)
        for (std::size_t c = 0; c < root.channels.size(); ++c)
            if (!isRotation(root.channels[c]) && channelAxis(root.channels[c]) != 1)
                onTheSpot.frame(f)[root.firstChannel + c] = 0;
    for (double degrees : {0.0, 90.0, 180.0, -135.0}) {
        const Motion turned = turnedAndScaled(walk, degrees, 1.0);
        const Motion spot = turnedAndScaled(onTheSpot, degrees, 1.0);
        const SkeletonTrack a = sampleSkeleton(turned), b = sampleSkeleton(spot);
        const detail::CarrierTurn turnA = detail::carrierTurnOf(turned, a, 0, 1);
        const detail::CarrierTurn turnB = detail::carrierTurnOf(spot, b, 0, 1);
        const int end = std::min(60, walk.frameCount - 1);
        const double travel = detail::cycleHeading(turnA, a, roles, 0, end, 0, 1.0);
        const double facing = detail::cycleHeading(turnB, b, roles, 0, end, 0, 1.0);
        const double untouched = detail::cycleHeading(detail::carrierTurnOf(walk, sampleSkeleton(walk), 0, 1),
                                                      sampleSkeleton(walk), roles, 0, end, 0, 1.0);
        EXPECT_LT(std::abs(portable::wrap180((travel - untouched) / kDegrees - degrees)), 1e-6) << degrees;
        EXPECT_LT(std::abs(portable::wrap180((facing - travel) / kDegrees)), 5.0) << degrees;
    }
}

TEST(HeadingFree, TurningAFrameTurnsTheCarrierAboutTheVertical) {
    const Motion& walk = *originals().inputs[0].motion;
    const SkeletonTrack track = sampleSkeleton(walk);
    const detail::CarrierTurn turn = detail::carrierTurnOf(walk, track, 0, 1);
    std::vector<double> frame(walk.frame(10), walk.frame(10) + walk.channelCount);
    detail::turnFrame(turn, 0.5 * portable::kPi, frame.data(), detail::carrierAngles(turn, walk.frame(10)));
    Motion one = walk;
    one.frameCount = 1;
    one.frames = frame;
    const SkeletonTrack turned = sampleSkeleton(one);
    const Eigen::Quaterniond quarter(Eigen::AngleAxisd(0.5 * portable::kPi, Eigen::Vector3d::UnitY()));
    const Eigen::Vector3d root = track.position(10, 0);
    // Every joint's position turns about the vertical through the world origin; the root's
    // rotation is pre-multiplied by the turn.
    for (int j = 0; j < track.jointCount; ++j)
        EXPECT_LT((turned.position(0, j) - quarter * track.position(10, j)).norm(), 1e-9 * (1 + root.norm())) << j;
    EXPECT_LT(turned.rotation(0, 0).angularDistance(quarter * track.rotation(10, 0)), 1e-9);
}
