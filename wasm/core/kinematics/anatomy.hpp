// Anatomical joint angles from any BVH skeleton: body axes from the motion, segment axes from
// the segment geometry, and flexion / abduction / axial rotation per joint in degrees.
//
// Nothing here reads channel letters or assumes the zero pose is a standing pose: a joint's
// channels only matter through the global positions and rotations they produce, so the same
// motion written with any rotation order, or with 3 or 6 channels per joint, gives the same
// angles (to rounding). Full definitions and the sign convention: docs/joint-angles.md.
//
// Segment frames. Every body segment gets an orthonormal frame (u = up, f = forward,
// l = the body's left), fixed in the local frame of the joint that carries the segment, and
// equal to the body's axes when the segment is in its neutral (standing) posture:
//   pelvis  l = right hip -> left hip; u = the pelvis' mean posture relative to the body's up
//           (rigs put the first spine joint anywhere around the hips, so no bone says where
//           the pelvis' up is), made orthogonal to l
//   chest   l = right -> left clavicle joint (right -> left shoulder when the clavicles meet);
//           u = chest -> the first joint towards the head that is away from the chest
//   thigh, shank, upper arm, forearm: -u = the long axis (joint -> next joint); l = the hinge
//           axis of the knee / ankle / elbow, estimated from the motion as the mean normal of
//           the plane of the two segments (bend-weighted); the pelvis / chest left if the limb
//           never bends
//   foot    f = ankle -> toe;  l = the ankle hinge
//   clavicle  l (pointing out) = clavicle -> shoulder joint; u = the chest's up
// Joint angles (parent frame P, child frame C, s = +1 left, -1 right):
//   flexion   the angle of the child's long axis projected into the parent's sagittal plane
//             (normal P.l), from its neutral direction. Robust to gimbal lock: it depends on
//             the long axis only, never on the twist of the child.
//   abduction the angle of the long axis out of that plane, positive away from the midline
//   rotation  the twist of the child about its long axis, relative to the parent frame carried
//             by flexion then abduction; positive = internal rotation
// so that R = Rflex * Rabd * Rrot (a Cardan sequence, as in the ISB joint coordinate systems).
// Flexion is positive for a forward-swinging hip or shoulder, a bending knee or elbow, a
// dorsiflexed ankle, a protracted (forward) clavicle and a forward-bending trunk.
#pragma once

#include "joint_roles.hpp"
#include "motion.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

namespace anechoic {

// How position channels of non-root joints combine with OFFSET. The BVH format leaves this
// open: three.js adds them; exporters such as Bandai's write the offset itself into the
// channels (which then replace it). Auto picks Replace when the channel values of (nearly)
// every such joint equal its offset in the first frame.
enum class PositionChannels { Auto, AddToOffset, ReplaceOffset };

// Global positions and rotations of every joint in every frame.
struct SkeletonTrack {
    int frameCount = 0;
    int jointCount = 0;
    double frameTime = 0;
    bool positionsReplaceOffsets = false;       // the convention Auto chose (or the one asked for)
    std::vector<Eigen::Vector3d> positions;     // frame * jointCount + joint
    std::vector<Eigen::Quaterniond> rotations;  // frame * jointCount + joint

    const Eigen::Vector3d& position(int frame, int joint) const {
        return positions[static_cast<std::size_t>(frame) * jointCount + joint];
    }
    const Eigen::Quaterniond& rotation(int frame, int joint) const {
        return rotations[static_cast<std::size_t>(frame) * jointCount + joint];
    }
};
SkeletonTrack sampleSkeleton(const Motion& motion, PositionChannels mode = PositionChannels::Auto);
// The track's joints, then the motion's end sites, in every frame: frames x (joints + end sites) x 3
// (what a viewer draws: end sites are the tips of head, hands and feet).
std::vector<double> jointAndEndSitePositions(const SkeletonTrack& track, const Motion& motion);

// The joints that get angles, and their angle components.
enum class AngleJoint : int {
    HipL,
    HipR,
    KneeL,
    KneeR,
    AnkleL,
    AnkleR,
    ShoulderL,
    ShoulderR,
    ElbowL,
    ElbowR,
    ClavicleL,
    ClavicleR,
    Spine,
};
constexpr int kAngleJointCount = 13;
enum class AngleComponent : int { Flexion, Abduction, Rotation };
constexpr int kAngleComponentCount = 3;
const char* angleJointName(AngleJoint joint);              // "hip_l", ..., "spine"
const char* angleComponentName(AngleComponent component);  // "flexion", "abduction", "rotation"
bool angleJointFromName(const std::string& name, AngleJoint& joint);
bool angleComponentFromName(const std::string& name, AngleComponent& component);
inline int angleColumn(AngleJoint joint, AngleComponent component) {
    return static_cast<int>(joint) * kAngleComponentCount + static_cast<int>(component);
}

// The body's axes in the file's coordinates, from the motion.
struct BodyAxes {
    Eigen::Vector3d up =
        Eigen::Vector3d::UnitY();  // from the mean pelvis-above-ankles direction, snapped to a file axis within 15 deg
    Eigen::Vector3d forward =
        Eigen::Vector3d::UnitZ();  // horizontal walking direction (pelvis travel), else the pelvis' mean facing
    Eigen::Vector3d left = Eigen::Vector3d::UnitX();  // up x forward
    bool upSnapped = false;
    double travel = 0;     // horizontal pelvis travel, first to last frame, file units
    double legLength = 0;  // hip -> knee -> ankle, mean of both sides, file units
    bool facesTravel =
        true;  // false when the pelvis faces against the travel (walking backwards or left/right swapped)
};

struct JointAngles {
    int frameCount = 0;
    double frameTime = 0;
    // frameCount x (kAngleJointCount * 3) degrees, column angleColumn(joint, component); each
    // column is continuous in time (unwrapped). Columns of unavailable joints hold NaN.
    Eigen::MatrixXd degrees;
    std::array<bool, kAngleJointCount> available{};
    BodyAxes body;
    bool positionsReplaceOffsets = false;

    double at(int frame, AngleJoint joint, AngleComponent component) const {
        return degrees(frame, angleColumn(joint, component));
    }
};

// The two segment frames a joint's angles are measured between, each fixed in the local frame of
// the BVH joint that carries it (columns u, f, l): what computeJointAngles uses, exposed so that
// synthesis can set a flexion exactly on a new pose of the same skeleton.
struct AngleJointFrames {
    bool available = false;
    int parentJoint = -1, childJoint = -1;
    Eigen::Matrix3d parentLocal = Eigen::Matrix3d::Identity(), childLocal = Eigen::Matrix3d::Identity();
    double side = 1;  // +1 left (and spine), -1 right
};
struct AnatomicalFrames {
    BodyAxes body;
    std::array<AngleJointFrames, kAngleJointCount> joints{};
};
// Body axes and segment frames estimated from the whole motion. Throws like computeJointAngles.
AnatomicalFrames anatomicalFrames(const Motion& motion, const SkeletonTrack& track, const JointRoles& roles,
                                  const std::string& fileName = "");
// Flexion, abduction, rotation (degrees; flexion and rotation not unwrapped) of `joint` from the
// global axes of its parent and child segment frames.
Eigen::Vector3d anglesBetweenFrames(AngleJoint joint, const Eigen::Matrix3d& parentGlobal,
                                    const Eigen::Matrix3d& childGlobal, double side);
// The global axis about which turning the child segment by +x (right hand) raises the flexion by x.
Eigen::Vector3d flexionAxis(AngleJoint joint, const Eigen::Matrix3d& parentGlobal, double side);

// Throws InputError (naming the missing roles) when the roles needed for the pelvis and the
// legs are absent; arm, clavicle and spine angles are computed when their roles exist.
JointAngles computeJointAngles(const Motion& motion, const SkeletonTrack& track, const JointRoles& roles,
                               const std::string& fileName = "");

}  // namespace anechoic
