// Synthetic humanoids for the joint-angle and gait tests: known anatomical rotations, written
// into a Motion with any rig frames (bones along any local axis), channel orders, 3 or 6
// channels per joint and file orientation (Y-up or Z-up).
//
// Anatomical model coordinates: u = +Y (up), f = +Z (forward), l = +X (the body's left).
#pragma once

#include "motion.hpp"
#include "portable_math.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace synthetic {

using Eigen::AngleAxisd;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDeg = anechoic::portable::kDegree;

// Joint indices of the model.
enum Index {
    Hips,
    Spine,
    Chest,
    Neck,
    Head,
    ClavL,
    ShL,
    ElbL,
    WrL,
    ClavR,
    ShR,
    ElbR,
    WrR,
    HipL,
    KneeL,
    AnkL,
    ToeL,
    HipR,
    KneeR,
    AnkR,
    ToeR,
    kCount
};

struct ModelJoint {
    const char* name;
    int parent;
    Vector3d offset;  // cm, model coordinates
};

inline std::vector<ModelJoint> model(const std::vector<std::string>& names) {
    const double clav = 8, shoulder = 15;
    std::vector<ModelJoint> j = {
        {"", -1, {0, 0, 0}},     {"", Hips, {0, 10, 0}},      {"", Spine, {0, 25, 0}},        {"", Chest, {0, 20, 0}},
        {"", Neck, {0, 10, 0}},  {"", Chest, {clav, 18, 0}},  {"", ClavL, {shoulder, 0, 0}},  {"", ShL, {0, -28, 0}},
        {"", ElbL, {0, -25, 0}}, {"", Chest, {-clav, 18, 0}}, {"", ClavR, {-shoulder, 0, 0}}, {"", ShR, {0, -28, 0}},
        {"", ElbR, {0, -25, 0}}, {"", Hips, {9, -5, 0}},      {"", HipL, {0, -42, 0}},        {"", KneeL, {0, -42, 0}},
        {"", AnkL, {0, 0, 13}},  {"", Hips, {-9, -5, 0}},     {"", HipR, {0, -42, 0}},        {"", KneeR, {0, -42, 0}},
        {"", AnkR, {0, 0, 13}},
    };
    for (int i = 0; i < kCount; ++i) j[i].name = names[i].c_str();
    return j;
}

inline const std::vector<std::string>& bandaiNames() {
    static const std::vector<std::string> n = {
        "Hips",       "Spine",  "Chest",      "Neck",       "Head",       "Shoulder_L", "UpperArm_L",
        "LowerArm_L", "Hand_L", "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R",     "UpperLeg_L",
        "LowerLeg_L", "Foot_L", "Toes_L",     "UpperLeg_R", "LowerLeg_R", "Foot_R",     "Toes_R"};
    return n;
}

// How the model is written into the file.
struct Encoding {
    std::vector<std::string> names = bandaiNames();
    Matrix3d fileFromModel = Matrix3d::Identity();  // e.g. Z-up files
    std::vector<Matrix3d> rigFrames;                // per joint: model axes of the rig's local axes; empty = identity
    std::vector<std::string> orders;                // per joint rotation order, e.g. "ZXY"; empty = all "ZXY"
    bool sixChannels = false;                       // position channels (= offset) on every joint
    double frameTime = 1.0 / 30;
};

// Random rig frames, including the Bandai-like case of bones along local +-X.
inline std::vector<Matrix3d> randomRigFrames(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<Matrix3d> frames;
    for (int i = 0; i < kCount; ++i) {
        Eigen::Vector4d q;
        for (int k = 0; k < 4; ++k) q[k] = static_cast<double>(rng() >> 11) / 9007199254740992.0 - 0.5;
        frames.push_back(Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix());
    }
    return frames;
}

// Pose of one frame: anatomical local rotations (relative to the parent's anatomical frame)
// and the root position, model coordinates.
struct ModelPose {
    std::vector<Quaterniond> local = std::vector<Quaterniond>(kCount, Quaterniond::Identity());
    Vector3d root = Vector3d(0, 90, 0);
};

inline Vector3d euler(const Matrix3d& r, const std::string& order) {
    const auto axis = [](char c) { return c - 'X'; };
    return r.eulerAngles(axis(order[0]), axis(order[1]), axis(order[2])) / kDeg;
}

inline anechoic::Motion makeMotion(int frames, const std::function<ModelPose(int)>& poseAt, const Encoding& e = {}) {
    using namespace anechoic;
    const std::vector<ModelJoint> joints = model(e.names);
    const auto rig = [&](int j) { return e.rigFrames.empty() ? Matrix3d::Identity() : e.rigFrames[j]; };
    Motion m;
    m.frameTime = e.frameTime;
    m.frameCount = frames;
    int column = 0;
    for (int j = 0; j < kCount; ++j) {
        Joint joint;
        joint.name = joints[j].name;
        joint.parent = joints[j].parent;
        const Matrix3d parentRig = joint.parent < 0 ? e.fileFromModel : rig(joint.parent);
        joint.offset = joint.parent < 0 ? Vector3d::Zero() : Vector3d(parentRig.transpose() * joints[j].offset);
        const std::string order = e.orders.empty() ? "ZXY" : e.orders[j];
        if (joint.parent < 0 || e.sixChannels)
            joint.channels = {ChannelType::Xposition, ChannelType::Yposition, ChannelType::Zposition};
        for (char c : order) joint.channels.push_back(static_cast<ChannelType>(3 + (c - 'X')));
        joint.firstChannel = column;
        column += static_cast<int>(joint.channels.size());
        m.joints.push_back(joint);
    }
    m.channelCount = column;
    for (int f = 0; f < frames; ++f) {
        const ModelPose pose = poseAt(f);
        std::vector<Matrix3d> global(kCount);  // model-anatomical global frames
        for (int j = 0; j < kCount; ++j) {
            const Matrix3d local = pose.local[j].toRotationMatrix();
            global[j] = joints[j].parent < 0 ? local : Matrix3d(global[joints[j].parent] * local);
        }
        for (int j = 0; j < kCount; ++j) {
            const Joint& joint = m.joints[j];
            // Rig global = file * model global * rig frame; local = parent rig global^-1 * rig global.
            const Matrix3d rigGlobal = e.fileFromModel * global[j] * rig(j);
            const Matrix3d parentGlobal = joint.parent < 0
                                              ? Matrix3d::Identity()
                                              : Matrix3d(e.fileFromModel * global[joint.parent] * rig(joint.parent));
            const Matrix3d local = parentGlobal.transpose() * rigGlobal;
            const std::string order = e.orders.empty() ? "ZXY" : e.orders[j];
            const Vector3d angles = euler(local, order);
            std::size_t c = 0;
            if (joint.parent < 0 || e.sixChannels) {
                const Vector3d p = joint.parent < 0 ? Vector3d(e.fileFromModel * pose.root) : joint.offset;
                for (int k = 0; k < 3; ++k) m.frames.push_back(p[k]);
                c = 3;
            }
            for (int k = 0; k < 3; ++k, ++c) m.frames.push_back(angles[k]);
        }
    }
    return m;
}

// Anatomical rotations by the documented convention (docs/joint-angles.md), model axes.
inline Quaterniond rot(const Vector3d& axis, double degrees) {
    return Quaterniond(AngleAxisd(degrees * kDeg, axis.normalized()));
}
// Hip, shoulder: flexion about -X, abduction about +Z (left) / -Z (right), internal rotation
// about the long axis -Y, positive for the left, negative for the right.
inline Quaterniond limb(double side, double flexion, double abduction, double rotation) {
    return rot(-Vector3d::UnitX(), flexion) * rot(side * Vector3d::UnitZ(), abduction) *
           rot(-Vector3d::UnitY(), side * rotation);
}
inline Quaterniond knee(double flexion) { return rot(Vector3d::UnitX(), flexion); }
inline Quaterniond elbow(double flexion) { return rot(-Vector3d::UnitX(), flexion); }
inline Quaterniond ankle(double dorsiflexion) { return rot(-Vector3d::UnitX(), dorsiflexion); }
// Clavicle: protraction about -Y (left) / +Y (right), elevation about +Z (left) / -Z (right).
inline Quaterniond clavicle(double side, double protraction, double elevation) {
    return rot(-side * Vector3d::UnitY(), protraction) * rot(side * Vector3d::UnitZ(), elevation);
}
// Trunk: forward flexion about +X, lean to the left about -Z, turn to the left about +Y.
inline Quaterniond trunk(double flexion, double lean, double turn) {
    return rot(Vector3d::UnitX(), flexion) * rot(-Vector3d::UnitZ(), lean) * rot(Vector3d::UnitY(), turn);
}

// A walker: pelvis at constant height moving forward at `speed` cm/s (0 = treadmill), feet
// planted for 60% of each `period`-second cycle (two-link IK for hip and knee, foot kept
// level), arms swinging; the right foot strikes at t = k * period + strikeOffset.
struct Walk {
    double period = 1.0, speed = 120, strikeOffset = 0.3;
    bool treadmill = false;
};
inline ModelPose walkerPose(double t, const Walk& w) {
    ModelPose pose;
    const double stride = (w.treadmill ? 120.0 : w.speed) * w.period, hipHeight = 67, thigh = 42, shank = 42;
    const double pelvisX = w.treadmill ? 0 : w.speed * t;
    pose.root = Vector3d(0, hipHeight + 5, pelvisX);
    for (int side = 0; side < 2; ++side) {
        const double s = side == 0 ? 1 : -1;
        // Phase 0 = this foot's strike; the left foot strikes half a cycle after the right.
        double phase = (t - w.strikeOffset) / w.period - (side == 0 ? 0.5 : 0.0);
        phase -= std::floor(phase);
        const double k = std::floor((t - w.strikeOffset) / w.period - (side == 0 ? 0.5 : 0.0));
        double footX, footY = 0;
        if (phase < 0.6) {
            // Planted where it struck: half the stance ahead of the pelvis at the strike.
            const double strikeX =
                w.treadmill ? 0.3 * stride
                            : w.speed * (w.strikeOffset + (k + (side == 0 ? 0.5 : 0.0)) * w.period) + 0.3 * stride;
            footX = w.treadmill ? strikeX - stride * phase : strikeX;
        } else {
            const double u = (phase - 0.6) / 0.4;
            const double lift = 0.5 - 0.5 * std::cos(2 * anechoic::portable::kPi * u);
            const double smooth = u * u * (3 - 2 * u);
            const double fromX =
                w.treadmill ? 0.3 * stride - 0.6 * stride
                            : w.speed * (w.strikeOffset + (k + (side == 0 ? 0.5 : 0.0)) * w.period) + 0.3 * stride;
            const double toX = w.treadmill ? 0.3 * stride : fromX + stride;
            footX = fromX + (toX - fromX) * smooth;
            footY = 12 * lift;
        }
        const double dx = footX - pelvisX, dy = hipHeight - footY;
        const double d = std::sqrt(dx * dx + dy * dy);
        const double cosInner =
            std::max(-1.0, std::min(1.0, (thigh * thigh + shank * shank - d * d) / (2 * thigh * shank)));
        const double kneeFlexion = 180.0 - std::acos(cosInner) / kDeg;
        const double hipFlexion =
            (std::atan2(dx, dy) + std::asin(std::min(1.0, shank * std::sin(kneeFlexion * kDeg) / d))) / kDeg;
        pose.local[side == 0 ? HipL : HipR] = limb(s, hipFlexion, 0, 0);
        pose.local[side == 0 ? KneeL : KneeR] = knee(kneeFlexion);
        pose.local[side == 0 ? AnkL : AnkR] = ankle(-(hipFlexion - kneeFlexion));
        const double swing =
            20 * std::sin(2 * anechoic::portable::kPi * ((t - w.strikeOffset) / w.period + (side == 0 ? 0.0 : 0.5)));
        pose.local[side == 0 ? ShL : ShR] = limb(s, swing, 5, 0);
        pose.local[side == 0 ? ElbL : ElbR] = elbow(20 + 0.5 * swing);
    }
    return pose;
}
// Jumping jacks, not a walk: both feet land together every `period` seconds, legs and arms
// spread in one jump and closed in the next (changed in the air only, so the planted feet are
// still), the pelvis bobbing in place and drifting forward at `drift` cm/s.
struct JumpingJacks {
    double period = 0.57, drift = 3.7;
};
inline ModelPose jumpingJacksPose(double t, const JumpingJacks& j) {
    ModelPose pose;
    const double phase = t / j.period - std::floor(t / j.period);
    const bool open = static_cast<long>(std::floor(t / j.period)) % 2 == 1;
    // On the ground for the first 40% of each jump, then a parabola 12 cm high.
    const double air = phase < 0.4 ? 0 : (phase - 0.4) / 0.6;
    const double height = 48 * air * (1 - air);
    // Spread (or closed) on the ground; in the air the legs move to the next jump's position.
    const double now = open ? 15 : 0, next = open ? 0 : 15;
    const double spread = now + (next - now) * (air * air * (3 - 2 * air));
    pose.root = Vector3d(0, 72 - 84 * (1 - std::cos(spread * kDeg)) + height, j.drift * t);
    for (int side = 0; side < 2; ++side) {
        const double s = side == 0 ? 1 : -1;
        pose.local[side == 0 ? HipL : HipR] = limb(s, 0, spread, 0);
        pose.local[side == 0 ? AnkL : AnkR] = rot(Vector3d::UnitZ(), -s * spread);
        pose.local[side == 0 ? ShL : ShR] = limb(s, 0, 20 + 8 * spread, 0);
        pose.local[side == 0 ? ElbL : ElbR] = elbow(10);
    }
    return pose;
}

inline anechoic::Motion makeWalk(double seconds, const Walk& w = {}, const Encoding& e = {}) {
    const int frames = static_cast<int>(std::round(seconds / e.frameTime)) + 1;
    return makeMotion(
        frames, [&](int f) { return walkerPose(f * e.frameTime, w); }, e);
}

}  // namespace synthetic
