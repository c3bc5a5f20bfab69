// Setting a flexion on one pose of a BVH skeleton: the step shared by synthesis (synthesis.hpp)
// and the reconstructed walks of the compare view (reconstruction_motion.hpp).
//
// The flexion of an anatomy.hpp joint is measured between two segment frames fixed in the local
// frames of BVH joints (AngleJointFrames). To give it a target value, the joint carrying the
// child segment is turned about the parent segment's flexion axis by (target - current flexion);
// its new local rotation is written back in its own rotation-channel order, nearest the current
// angles, so the channels stay continuous. Everything below that joint moves with it.
#pragma once

#include "anatomy.hpp"
#include "euler.hpp"
#include "motion.hpp"

#include <Eigen/Geometry>

#include <array>
#include <vector>

namespace anechoic {

// Rotation channel columns (in channel order) of a joint with exactly three distinct rotation axes.
bool eulerChannels(const Joint& joint, EulerOrder& order, std::array<int, 3>& columns);

// True when `ancestor` is above `joint` in the hierarchy (not the joint itself).
bool isStrictAncestor(const std::vector<Joint>& joints, int ancestor, int joint);

// Local and global rotations of every joint for one frame's channel values.
void jointRotations(const std::vector<Joint>& joints, const double* channels, std::vector<Eigen::Quaterniond>& locals,
                    std::vector<Eigen::Quaterniond>& rotations);

// Sets the flexion of `joint`, measured between `frames`, to `target` degrees on the pose
// `channels`. `locals` and `rotations` must hold jointRotations(channels) and are kept up to
// date. Preconditions (checked by the callers when they build their DoF lists): the child joint
// has three distinct rotation channels and the parent joint is its strict ancestor.
void setFlexion(const std::vector<Joint>& joints, AngleJoint joint, const AngleJointFrames& frames, double target,
                double* channels, std::vector<Eigen::Quaterniond>& locals, std::vector<Eigen::Quaterniond>& rotations);

}  // namespace anechoic
