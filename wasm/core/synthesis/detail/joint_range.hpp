// The plausibility report's range of motion (issue #15, item 4): each joint's local rotation as a
// rotation vector (degrees, three components) about the joint's reference rotation, the mean
// rotation of the neutral mean cycle. Unlike Euler channels, this space neither wraps nor trades
// angles near gimbal lock, and a blend of styles stays within their spread (rotation_blend.hpp
// blends the same log map), so what leaves the recorded range is what the model's flexions, the
// foot lock or an extrapolation add.
#pragma once

#include "gait_cycles.hpp"
#include "synthesis.hpp"

#include <Eigen/Geometry>

#include <vector>

namespace anechoic::detail {

// Rotation vector (axis x angle, angle in [0, pi]) of a unit quaternion, and back.
Eigen::Vector3d logMap(Eigen::Quaterniond q);
Eigen::Quaterniond expMap(const Eigen::Vector3d& v);

// The joints whose rotation is checked: below the carrier (the carrier and the joints above it
// carry the body's heading, not a joint angle) and with a rotation channel.
std::vector<bool> rangeJoints(const SynthesisModel& m);

// Per joint, its reference rotation: the normalised mean of its local rotation over 64 phases of
// the neutral mean cycle (identity for a joint not in rangeJoints).
std::vector<Eigen::Quaterniond> referenceRotations(const SynthesisModel& m);

// The rotation vector (degrees) of the joint's local rotation in `frame` (all channels) about `reference`.
Eigen::Vector3d rotationAboutReference(const Joint& joint, const Eigen::Quaterniond& reference, const double* frame);

// A trial whose kept gait cycles went into the mean cycles.
struct RecordedTrial {
    const Motion* motion;
    const GaitAnalysis* gait;
};

// SynthesisModel::jointRange over the frames of the trials' kept cycles (of 2 frames or more, as
// in the mean cycles; frame i = i % loopPeriod in a looping clip) and over the styles' mean cycles
// as the model holds them (their harmonics can overshoot a noisy channel's frames: CMU fingers by
// 1.4 degrees, which one-hot walks then left). The joints below the carrier, which turning a trial
// to the common heading leaves as they are: the BVH frames as recorded.
Eigen::MatrixXd recordedJointRange(const SynthesisModel& m, const std::vector<RecordedTrial>& trials);

// What the report checks against: the model's jointRange, or in model files written before it the
// range over every style's mean cycle (64 phases).
RangeOfMotion rangeOfMotion(const SynthesisModel& m);

}  // namespace anechoic::detail
