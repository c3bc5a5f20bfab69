// The stance-foot lock (detail/foot_lock.hpp): the two-bone IK puts the ankle where it is asked,
// keeps the foot's world orientation and leaves the rest of the body alone; the lock table is 0
// at touch-down and holds the pivot still through a stance.
#include "anatomy.hpp"
#include "detail/foot_lock.hpp"
#include "joint_roles.hpp"
#include "synthesis.hpp"

#include "trial_sets.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <tuple>

using namespace anechoic;

namespace {

const anechoic::testing::ParsedTrials& corpus() {
    static const anechoic::testing::ParsedTrials c = anechoic::testing::demoTrials(2, 1);
    return c;
}

SkeletonTrack trackOf(const Motion& skeleton, const std::vector<double>& channels) {
    Motion m = skeleton;
    m.frameCount = 1;
    m.frames = channels;
    return sampleSkeleton(m, PositionChannels::AddToOffset);
}

// Two feet moving along x over a cycle of M samples: each from x = start[side], per sample moving by
// step(side, i) to the next one, at clearance(side, i) above its planted height.
template <typename Step, typename Clearance>
detail::FootSamples walkingFeet(int M, bool toes, const std::array<double, 2>& start, const Step& step,
                                const Clearance& clearance) {
    detail::FootSamples samples(M, toes);
    for (int side = 0; side < 2; ++side) {
        Eigen::Vector3d at(start[side], 0, 0);
        for (int i = 0; i < M; ++i) {
            const Eigen::Vector3d move(step(side, i), 0, 0);
            samples.clearance[i][side] = clearance(side, i);
            samples.from[i][side] = at;
            samples.to[i][side] = at + move;
            at += move;
        }
    }
    return samples;
}

// The world rotations and positions of a one-frame track, as moveAnkle takes them.
struct Pose {
    std::vector<Eigen::Quaterniond> rotations;
    std::vector<Eigen::Vector3d> positions;
};
Pose poseOf(const SkeletonTrack& track) {
    Pose p{std::vector<Eigen::Quaterniond>(track.jointCount), std::vector<Eigen::Vector3d>(track.jointCount)};
    for (int j = 0; j < track.jointCount; ++j) {
        p.rotations[j] = track.rotation(0, j);
        p.positions[j] = track.position(0, j);
    }
    return p;
}

}  // namespace

// Both IKs: about the plane of thigh and shank (a skeleton without knee-flexion frames), and with
// the knee-flexion DoF's segment frames, about its flexion axis only, as a hinge: then the knee's new
// local rotation is the old one turned about that axis (in the hip's frame). (About the plane
// instead, the lock gave the demo's hinge knees 1-2° of twist and abduction, outside the recorded
// range.)
TEST(FootLock, TwoBoneIkPutsTheAnkleAtTheTargetAndKeepsTheFoot) {
    const Motion& motion = *corpus().inputs[0].motion;
    const JointRoles roles = findJointRoles(motion);
    const AnatomicalFrames frames =
        anatomicalFrames(motion, sampleSkeleton(motion, PositionChannels::AddToOffset), roles);
    for (int side = 0; side < 2; ++side)
        for (bool hinged : {false, true}) {
            const int ankle = roles[roleAt(static_cast<int>(BodyRole::AnkleL) + side)];
            const AngleJoint knee = side == 0 ? AngleJoint::KneeL : AngleJoint::KneeR;
            SynthesisDof dof;
            dof.dof = {knee, AngleComponent::Flexion};
            dof.frames = frames.joints[static_cast<int>(knee)];
            dof.applied = true;
            const LegChain leg =
                hinged ? detail::legChainOf(motion.joints, ankle, {dof}) : detail::legChainOf(motion.joints, ankle);
            ASSERT_TRUE(leg.valid());
            ASSERT_NEAR(leg.hingeInHip.norm(), hinged ? 1.0 : 0.0, 1e-12)
                << "the demo's knee frames are the hip's and the knee's joints";
            for (int frame : {0, 7, 19}) {
                std::vector<double> channels(motion.frame(frame), motion.frame(frame) + motion.channelCount);
                const SkeletonTrack before = trackOf(motion, channels);
                const auto [rotations, positions] = poseOf(before);
                // Within reach: a little towards the hip and sideways (a stretched leg cannot go further).
                const Eigen::Vector3d offset =
                    0.05 * (positions[leg.hip] - positions[ankle]) + Eigen::Vector3d(2.0, 0.0, -1.5);
                detail::moveAnkle(motion.joints, leg, offset, channels.data(), rotations, positions);
                const SkeletonTrack after = trackOf(motion, channels);
                EXPECT_LT((after.position(0, ankle) - (before.position(0, ankle) + offset)).norm(), 1e-6) << frame;
                EXPECT_LT(after.rotation(0, ankle).angularDistance(before.rotation(0, ankle)), 1e-9) << frame;
                EXPECT_LT((after.position(0, leg.hip) - before.position(0, leg.hip)).norm(), 1e-9);
                // With a turn of the foot: the ankle where it was asked, the foot's world orientation turned.
                std::vector<double> turned(motion.frame(frame), motion.frame(frame) + motion.channelCount);
                const Eigen::AngleAxisd footTurn(0.3, Eigen::Vector3d(0.6, 0.0, 0.8));
                detail::moveAnkle(motion.joints, leg, offset, turned.data(), rotations, positions,
                                  footTurn.angle() * footTurn.axis());
                const SkeletonTrack footTurned = trackOf(motion, turned);
                EXPECT_LT((footTurned.position(0, ankle) - (before.position(0, ankle) + offset)).norm(), 1e-6) << frame;
                EXPECT_LT(footTurned.rotation(0, ankle).angularDistance(footTurn * before.rotation(0, ankle)), 1e-9)
                    << frame;
                const int otherAnkle = roles[roleAt(static_cast<int>(BodyRole::AnkleL) + 1 - side)];
                EXPECT_LT((after.position(0, otherAnkle) - before.position(0, otherAnkle)).norm(), 1e-9);
                if (!hinged) continue;
                const auto localKnee = [&](const SkeletonTrack& t) {
                    return t.rotation(0, leg.hip).conjugate() * t.rotation(0, leg.knee);
                };
                const Eigen::AngleAxisd turn(localKnee(after) * localKnee(before).conjugate());
                EXPECT_GT(std::abs(turn.angle()), 1e-3) << "the offset needs the knee to bend, frame " << frame;
                EXPECT_GT(std::abs(turn.axis().dot(leg.hingeInHip)), 1 - 1e-9) << frame;
            }
        }
}

// A target out of reach straightens the knee only as far as the styles' straightest knee
// (LegChain::straightest): without it, reaching for a planted foot bent Bandai's knees backwards by
// up to 27° (proud 1: 21°).
TEST(FootLock, TheKneeStraightensNoFurtherThanTheStraightest) {
    const Motion& motion = *corpus().inputs[0].motion;
    const JointRoles roles = findJointRoles(motion);
    const SkeletonTrack track = sampleSkeleton(motion, PositionChannels::AddToOffset);
    const AnatomicalFrames frames = anatomicalFrames(motion, track, roles);
    const int ankle = roles[roleAt(static_cast<int>(BodyRole::AnkleL))];
    SynthesisDof dof;
    dof.dof = {AngleJoint::KneeL, AngleComponent::Flexion};
    dof.frames = frames.joints[static_cast<int>(AngleJoint::KneeL)];
    dof.applied = true;
    LegChain leg = detail::legChainOf(motion.joints, ankle, {dof});
    ASSERT_EQ(leg.kneeDof, 0);
    const auto flexionOf = [&](const SkeletonTrack& t) {
        return anglesBetweenFrames(
            AngleJoint::KneeL, t.rotation(0, leg.hip).toRotationMatrix() * dof.frames.parentLocal,
            t.rotation(0, leg.knee).toRotationMatrix() * dof.frames.childLocal, dof.frames.side)[0];
    };
    int tried = 0;
    for (int frame = 0; frame < motion.frameCount; frame += 5) {
        const std::vector<double> start(motion.frame(frame), motion.frame(frame) + motion.channelCount);
        const SkeletonTrack before = trackOf(motion, start);
        const double flexion = flexionOf(before);
        if (flexion < 20) continue;  // a bent knee, so that straightening it shows
        ++tried;
        const auto [rotations, positions] = poseOf(before);
        // Far beyond the straight leg's reach, away from the hip.
        const Eigen::Vector3d offset = 0.5 * (positions[ankle] - positions[leg.hip]);
        std::vector<double> free = start, floored = start;
        leg.straightest = -360;
        detail::moveAnkle(motion.joints, leg, offset, free.data(), rotations, positions);
        leg.straightest = flexion - 10;
        detail::moveAnkle(motion.joints, leg, offset, floored.data(), rotations, positions);
        EXPECT_LT(flexionOf(trackOf(motion, free)), flexion - 15) << "frame " << frame << ": the free knee straightens";
        EXPECT_NEAR(flexionOf(trackOf(motion, floored)), flexion - 10, 1e-6) << "frame " << frame;
    }
    EXPECT_GT(tried, 3);
}

// A walk has no flight: where neither foot would be planted (both lifted, as in doubled slow
// styles), the foot that touched down last stays locked, held where it stood and pulled down,
// until the other lands.
TEST(FootLock, TheLastFootDownHoldsUntilTheOtherLands) {
    constexpr int M = 64, up = 1;
    constexpr double band = 0.04, slow = 0.01;
    // Left: stance 0..23, lifted from 24 (a gap until the right lands at 32). Right: swing until
    // 31, stance 32..55, lifted from 56 (a gap until the left lands at 0 again).
    const auto inStance = [](int side, int i) { return side == 0 ? i < 24 : (i >= 32 && i < 56); };
    const detail::FootSamples samples = walkingFeet(
        M, false, {0.0, 0.1}, [&](int side, int i) { return inStance(side, i) ? -0.001 : 0.05; },
        [&](int side, int i) { return inStance(side, i) ? 0.0 : 0.1; });
    const Eigen::MatrixXd table = detail::footLockTable(samples, up, band, slow, 0.02);
    for (const auto& [side, last, gap] : {std::tuple{0, 23, 24}, std::tuple{1, 55, 56}}) {
        const Eigen::Vector3d planted = samples.from[last][side] + table.block<1, 3>(last, 3 * side).transpose();
        for (int i = gap; i < gap + 8; ++i) {
            const Eigen::Vector3d held = samples.from[i][side] + table.block<1, 3>(i, 3 * side).transpose();
            EXPECT_NEAR(held.x(), planted.x(), 1e-9) << "side " << side << ", sample " << i;
            EXPECT_LE(samples.clearance[i][side] + table(i, 3 * side + up), 0.25 * band + 1e-12) << side << " " << i;
        }
    }
    // Where the other foot carries the body, a lifted foot swings: the left at 40 is not held.
    const Eigen::Vector3d swinging = samples.from[40][0] + table.block<1, 3>(40, 0).transpose();
    EXPECT_GT(std::abs(swinging.x() - (samples.from[23][0] + table.block<1, 3>(23, 0).transpose()).x()), 0.1);
}

// Heel -> flat -> toe: a stance foot standing on its ankle whose toes rise again after they came down
// (Bandai old 2 and sad 2 stood on their heels in late stance, toes up to 40°, while the swing foot
// skimmed the floor) is turned about the ankle so its toes stay as low as they were; the toes coming
// down after touch-down (the heel rocker) are left alone; over the swing the turn returns to none,
// never putting the toes below the foot's lowest point.
TEST(FootLock, StanceToesStayDownOnceDown) {
    constexpr int M = 64, up = 1;
    constexpr double band = 0.04, slow = 0.01, length = 0.16, drop = 0.075;  // toes 7.5 cm below the ankle when flat
    // Left: stance 0..39 on its ankle (clearance 0), toes 3 cm up at touch-down, down at 10..20, then
    // rising to 8 cm at 39; swing 40..63. Right: stance 24..63 (no toes among its points), swing 0..23.
    const auto inStance = [](int side, int i) { return side == 0 ? i < 40 : i >= 24; };
    const auto toesUp = [](int i) { return i < 10 ? 0.03 * (10 - i) / 10 : i <= 20 ? 0.0 : 0.08 * (i - 20) / 19; };
    detail::FootSamples samples = walkingFeet(
        M, true, {0.0, 0.3}, [&](int side, int i) { return inStance(side, i) ? -0.001 : 0.05; },
        [&](int side, int i) { return inStance(side, i) ? 0.0 : 0.1; });
    for (int i = 0; i < M; ++i) {
        const double toes = samples.clearance[i][0] + (inStance(0, i) ? toesUp(i) : 0.02);
        const double height = toes - samples.clearance[i][0] - drop;
        samples.toeClearance[i] = {toes, samples.clearance[i][1]};
        samples.toe[i] = {Eigen::Vector3d(std::sqrt(length * length - height * height), height, 0),
                          Eigen::Vector3d::Zero()};
    }
    const Eigen::MatrixXd table = detail::footLockTable(samples, up, band, slow, 0.02);
    ASSERT_EQ(table.cols(), 12);
    const auto turnOf = [&](int i) { return Eigen::Vector3d(table.block<1, 3>(i, 6).transpose()); };  // left
    const auto toesAfter = [&](int i) {  // the left toes' clearance once the foot is turned
        const Eigen::Vector3d turn = turnOf(i);
        const double angle = turn.norm();
        const Eigen::Vector3d toe = samples.toe[i][0];
        const Eigen::Vector3d turned = angle > 0 ? Eigen::Vector3d(Eigen::AngleAxisd(angle, turn / angle) * toe) : toe;
        return samples.toeClearance[i][0] + turned[up] - toe[up];
    };
    for (int i = 0; i <= 20; ++i) EXPECT_NEAR(turnOf(i).norm(), 0.0, 1e-12) << "toes coming down, sample " << i;
    for (int i = 21; i < 40; ++i) {
        EXPECT_LE(toesAfter(i), 0.25 * band + 1e-9) << "stance, sample " << i;
        EXPECT_GE(toesAfter(i), samples.clearance[i][0] - 1e-9) << "stance, sample " << i;
    }
    EXPECT_GT(turnOf(39).norm(), 0.3) << "the heel stand at lift-off is turned down by about 30°";
    for (int i = 40; i < M; ++i) EXPECT_GE(toesAfter(i), samples.clearance[i][0] - 1e-9) << "swing, sample " << i;
    EXPECT_NEAR(turnOf(M - 1).norm(), 0.0, 0.02) << "the turn returns to none by touch-down";
    EXPECT_NEAR(table.rightCols<3>().norm(), 0.0, 1e-12) << "a foot without toes is never turned";
}

// Stances shorter than 1/32 of the cycle are swings: a swing foot stalling near the floor for a few
// samples is not pinned (Bandai chimpira 2 swapped the feet's roles at its hand-overs: the lifting
// foot pulled down, the grounded one raised by the swing clearance; 90th percentile 38 cm/s).
TEST(FootLock, ShortStancesAreSwings) {
    constexpr int M = 256, up = 1;  // the cycle's 1/32: 8 samples
    constexpr double band = 0.04, slow = 0.01, clearance = 0.02;
    // Left: stance 0..143. Right: stance 128..255, swing 0..127 with a stall near the floor at 40..46
    // (7 samples) and at 80..87 (8: a stance).
    const auto planted = [](int side, int i) { return side == 0 ? i < 144 : i >= 128; };
    const auto stalled = [](int side, int i) { return side == 1 && ((i >= 40 && i <= 46) || (i >= 80 && i <= 87)); };
    const detail::FootSamples samples = walkingFeet(
        M, false, {0.0, 0.3},
        [&](int side, int i) { return stalled(side, i)   ? 0.0
                                      : planted(side, i) ? -0.001
                                                         : 0.02; },
        [&](int side, int i) { return planted(side, i)   ? 0.0
                                      : stalled(side, i) ? 0.5 * band
                                                         : 0.1; });
    const Eigen::MatrixXd table = detail::footLockTable(samples, up, band, slow, clearance);
    for (int i = 40; i <= 46; ++i)
        EXPECT_GE(samples.clearance[i][1] + table(i, 3 + up), clearance - 1e-12) << "the right foot pinned at " << i;
    for (int i = 80; i <= 87; ++i)
        EXPECT_LE(samples.clearance[i][1] + table(i, 3 + up), 0.25 * band + 1e-12) << "not pinned at " << i;
}
