// Joint angles: known anatomical rotations are recovered to 1e-9 whatever the rig frames,
// channel orders, channel counts and file orientation; flexion survives gimbal lock; real
// files give the same angles when rewritten in another rotation order.
#include "anatomy.hpp"
#include "bvh.hpp"
#include "joint_roles.hpp"
#include "synthetic_walker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace anechoic;
using namespace synthetic;

namespace {

// Smooth, distinct trajectories per joint and component (degrees).
double wave(int frame, int joint, int component, double amplitude, double centre) {
    return centre + amplitude * std::sin(0.21 * frame + 0.7 * joint + 1.3 * component) +
           0.3 * amplitude * std::cos(0.05 * frame * (1 + component) + joint);
}

struct Expected {
    AngleJoint joint;
    AngleComponent component;
    std::function<double(int)> value;
};

// A pose sequence with every joint moving, its expected angles, and the frame count.
constexpr int kFrames = 60;
ModelPose richPose(int f) {
    ModelPose p;
    p.root = Vector3d(0, 90, 2.0 * f);
    p.local[Hips] = rot(Vector3d::UnitY(), 25 * std::sin(0.07 * f));  // heading changes, no tilt
    p.local[Chest] = trunk(wave(f, Chest, 0, 10, 5), wave(f, Chest, 1, 6, 0), wave(f, Chest, 2, 12, 0));
    for (int side = 0; side < 2; ++side) {
        const double s = side == 0 ? 1 : -1;
        const int o = side == 0 ? 0 : 4;  // left/right joint index distance in the model
        p.local[HipL + o] =
            limb(s, wave(f, HipL + o, 0, 30, 10), wave(f, HipL + o, 1, 10, 5), wave(f, HipL + o, 2, 20, 0));
        p.local[KneeL + o] = knee(wave(f, KneeL + o, 0, 30, 35));
        p.local[AnkL + o] = ankle(wave(f, AnkL + o, 0, 15, 0));
        p.local[ClavL + o] = clavicle(s, wave(f, ClavL + o, 0, 8, 0), wave(f, ClavL + o, 1, 6, 3));
        // Shoulder angles are relative to the chest: undo the clavicle's rotation.
        p.local[ShL + o] =
            p.local[ClavL + o].conjugate() *
            limb(s, wave(f, ShL + o, 0, 40, 10), wave(f, ShL + o, 1, 15, 20), wave(f, ShL + o, 2, 30, 0));
        p.local[ElbL + o] = elbow(wave(f, ElbL + o, 0, 30, 50));
    }
    return p;
}
std::vector<Expected> richExpected() {
    std::vector<Expected> e;
    const auto add = [&](AngleJoint j, AngleComponent c, int joint, int component, double amplitude, double centre) {
        e.push_back({j, c, [=](int f) { return wave(f, joint, component, amplitude, centre); }});
    };
    const AngleComponent F = AngleComponent::Flexion, A = AngleComponent::Abduction, R = AngleComponent::Rotation;
    add(AngleJoint::Spine, F, Chest, 0, 10, 5);
    add(AngleJoint::Spine, A, Chest, 1, 6, 0);
    add(AngleJoint::Spine, R, Chest, 2, 12, 0);
    for (int side = 0; side < 2; ++side) {
        const int o = side == 0 ? 0 : 4;
        const auto j = [&](AngleJoint left) { return static_cast<AngleJoint>(static_cast<int>(left) + side); };
        add(j(AngleJoint::HipL), F, HipL + o, 0, 30, 10);
        add(j(AngleJoint::HipL), A, HipL + o, 1, 10, 5);
        add(j(AngleJoint::HipL), R, HipL + o, 2, 20, 0);
        add(j(AngleJoint::KneeL), F, KneeL + o, 0, 30, 35);
        add(j(AngleJoint::AnkleL), F, AnkL + o, 0, 15, 0);
        add(j(AngleJoint::ShoulderL), F, ShL + o, 0, 40, 10);
        add(j(AngleJoint::ShoulderL), A, ShL + o, 1, 15, 20);
        add(j(AngleJoint::ShoulderL), R, ShL + o, 2, 30, 0);
        add(j(AngleJoint::ElbowL), F, ElbL + o, 0, 30, 50);
        add(j(AngleJoint::ClavicleL), F, ClavL + o, 0, 8, 0);
        add(j(AngleJoint::ClavicleL), A, ClavL + o, 1, 6, 3);
        // Pure hinges have no abduction or rotation.
        for (AngleJoint hinge : {j(AngleJoint::KneeL), j(AngleJoint::ElbowL), j(AngleJoint::AnkleL)})
            for (AngleComponent c : {A, R}) e.push_back({hinge, c, [](int) { return 0.0; }});
    }
    return e;
}

JointAngles anglesOf(const Motion& m) {
    const JointRoles roles = findJointRoles(m);
    return computeJointAngles(m, sampleSkeleton(m), roles, "synthetic");
}

void expectRecovered(const Motion& m, double tolerance) {
    const JointAngles a = anglesOf(m);
    for (const Expected& e : richExpected()) {
        ASSERT_TRUE(a.available[static_cast<int>(e.joint)]) << angleJointName(e.joint);
        for (int f = 0; f < kFrames; ++f)
            ASSERT_NEAR(a.at(f, e.joint, e.component), e.value(f), tolerance)
                << angleJointName(e.joint) << "." << angleComponentName(e.component) << " frame " << f;
    }
}

}  // namespace

TEST(Anatomy, RecoversKnownRotationsOnAStandingRig) { expectRecovered(makeMotion(kFrames, richPose), 1e-9); }

TEST(Anatomy, RecoversKnownRotationsWhateverTheRigFramesAndChannelOrders) {
    const char* const orders[] = {"XYZ", "ZXY", "YZX", "ZYX", "XZY", "YXZ"};
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        Encoding e;
        e.rigFrames = randomRigFrames(seed);  // bones along arbitrary local axes, no standing zero pose
        for (int j = 0; j < kCount; ++j) e.orders.push_back(orders[(j + seed) % 6]);
        e.sixChannels = seed % 2 == 1;
        SCOPED_TRACE("seed " + std::to_string(seed));
        expectRecovered(makeMotion(kFrames, richPose, e), 1e-9);
    }
}

TEST(Anatomy, ZUpFileGivesTheSameAngles) {
    Encoding e;
    e.fileFromModel = Eigen::AngleAxisd(90 * kDeg, Vector3d::UnitX()).toRotationMatrix();  // model +Y -> file +Z
    e.orders.assign(kCount, "XYZ");
    const Motion m = makeMotion(kFrames, richPose, e);
    expectRecovered(m, 1e-9);
    const JointAngles a = anglesOf(m);
    EXPECT_TRUE(a.body.upSnapped);
    EXPECT_NEAR(a.body.up.z(), 1.0, 1e-12);
    // Walking along model +Z = file -Y.
    EXPECT_NEAR(a.body.forward.y(), -1.0, 1e-6);
    EXPECT_NEAR(a.body.left.x(), 1.0, 1e-6);
}

TEST(Anatomy, SameMotionInZXYAndXYZWithThreeOrSixChannelsAgrees) {
    Encoding zxy, xyz;
    zxy.orders.assign(kCount, "ZXY");
    xyz.orders.assign(kCount, "XYZ");
    xyz.sixChannels = true;
    xyz.rigFrames = zxy.rigFrames = randomRigFrames(7);
    const JointAngles a = anglesOf(makeMotion(kFrames, richPose, zxy));
    const JointAngles b = anglesOf(makeMotion(kFrames, richPose, xyz));
    for (int c = 0; c < a.degrees.cols(); ++c)
        for (int f = 0; f < kFrames; ++f) {
            if (!std::isnan(a.degrees(f, c))) {
                ASSERT_NEAR(a.degrees(f, c), b.degrees(f, c), 1e-9) << "column " << c;
            }
        }
}

TEST(Anatomy, ElbowFlexionIgnoresForearmTwistThroughGimbalLock) {
    // A forearm twisted by 0..120 deg about its long axis on top of a steady 30 deg flexion:
    // ZXY Euler angles of that joint pass through gimbal lock; the flexion must not move.
    Encoding e;
    e.orders.assign(kCount, "ZXY");
    e.rigFrames = randomRigFrames(11);
    const auto pose = [](int f) {
        ModelPose p = richPose(f);
        p.local[ElbL] = elbow(30) * rot(-Vector3d::UnitY(), 2.0 * f);
        return p;
    };
    const JointAngles a = anglesOf(makeMotion(kFrames, pose, e));
    for (int f = 0; f < kFrames; ++f) {
        ASSERT_NEAR(a.at(f, AngleJoint::ElbowL, AngleComponent::Flexion), 30.0, 1e-9) << "frame " << f;
        ASSERT_NEAR(a.at(f, AngleJoint::ElbowL, AngleComponent::Abduction), 0.0, 1e-9) << "frame " << f;
    }
}

TEST(Anatomy, MissingLegRolesAreAnInputErrorNamingThem) {
    Encoding e;
    e.names = bandaiNames();
    e.names[KneeL] = "Thing1";
    e.names[AnkL] = "Thing2";
    e.names[ToeL] = "Thing3";
    const Motion m = makeMotion(5, richPose, e);
    try {
        anglesOf(m);
        FAIL() << "expected an InputError";
    } catch (const InputError& error) {
        EXPECT_NE(error.diagnostic().message.find("knee_l"), std::string::npos) << error.diagnostic().message;
        EXPECT_NE(error.diagnostic().message.find("ankle_l"), std::string::npos) << error.diagnostic().message;
    }
}

TEST(Anatomy, PositionChannelsEqualToOffsetsAreReadAsReplacingThem) {
    Encoding e;
    e.sixChannels = true;
    const Motion m = makeMotion(3, richPose, e);
    const SkeletonTrack replace = sampleSkeleton(m);
    EXPECT_TRUE(replace.positionsReplaceOffsets);
    const SkeletonTrack add = sampleSkeleton(m, PositionChannels::AddToOffset);
    // Thigh length: 42 when replacing, 84 when adding the channel to the offset.
    EXPECT_NEAR((replace.position(0, KneeL) - replace.position(0, HipL)).norm(), 42.0, 1e-9);
    EXPECT_NEAR((add.position(0, KneeL) - add.position(0, HipL)).norm(), 84.0, 1e-9);
}

// Real data: rewrite every rotation of a real file in XYZ order and compare.
namespace {
std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}
Motion reorderedToXYZ(const Motion& m) {
    Motion out = m;
    out.frames.clear();
    int column = 0;
    for (Joint& j : out.joints) {
        std::vector<ChannelType> channels;
        for (ChannelType c : j.channels)
            if (!isRotation(c)) channels.push_back(c);
        channels.insert(channels.end(), {ChannelType::Xrotation, ChannelType::Yrotation, ChannelType::Zrotation});
        j.channels = channels;
        j.firstChannel = column;
        column += static_cast<int>(channels.size());
    }
    out.channelCount = column;
    for (int f = 0; f < m.frameCount; ++f)
        for (std::size_t i = 0; i < m.joints.size(); ++i) {
            const Joint& j = m.joints[i];
            for (std::size_t c = 0; c < j.channels.size(); ++c)
                if (!isRotation(j.channels[c])) out.frames.push_back(m.frame(f)[j.firstChannel + c]);
            const Vector3d xyz = euler(localRotation(j, m.frame(f)).toRotationMatrix(), "XYZ");
            out.frames.insert(out.frames.end(), {xyz.x(), xyz.y(), xyz.z()});
        }
    return out;
}
}  // namespace

TEST(AnatomyRealData, RealWalksGiveTheSameAnglesInAnotherRotationOrder) {
    const std::string dir = std::string(ANECHOIC_SHARED_DATA);
    const std::string files[] = {dir + "/bandai-d1-walk/dataset-1_walk_normal_001.bvh",
                                 dir + "/bvh-edge/real/mixed_eol__cmu_walk_120fps__bvh-matlab_walk.bvh",
                                 dir + "/bvh-edge/real/mixed_rot_orders_XYZ_YXZ__animated_drawings_fair1_zombie.bvh"};
    if (!std::ifstream(files[0])) GTEST_SKIP() << "shared data not found at " << dir;
    for (const std::string& path : files) {
        const Motion m = readBvh(readText(path), path);
        const JointAngles a = anglesOf(m);
        const JointAngles b = anglesOf(reorderedToXYZ(m));
        double worst = 0;
        for (int c = 0; c < a.degrees.cols(); ++c)
            for (int f = 0; f < a.frameCount; ++f)
                if (!std::isnan(a.degrees(f, c))) worst = std::max(worst, std::abs(a.degrees(f, c) - b.degrees(f, c)));
        EXPECT_LT(worst, 1e-9) << path;
    }
}
