// Stance feet locked to the ground (issue #15, item 3): the carrier's path follows the planted
// foot on average (ground_contact.cpp), but within a stance the blended legs still
// move the foot over the ground (double support, hand-over between heel and toe, blends whose
// legs step less than the body travels). Per blend, one cycle of poses is sampled: a foot is in
// stance while its lowest point is within the contact band of its planted height and moves
// slowly over the ground; through a
// stance the offset D that keeps that lowest point (the pivot: heel, then toe) where it was is
// integrated, with D = 0 at touch-down (the foot lands where the pose puts it) and the pivot
// pulled to within a tolerance of its planted height; over the swing D returns smoothly to the
// next touch-down's value, raised to a clearance while the other foot is in stance. A pose rolls
// a raised swing foot toes-up about the ankle (a few degrees), then moves each ankle by the rest
// of D with a closed-form two-bone IK (hip and knee turned, the foot's world orientation kept).
#pragma once

#include "motion.hpp"
#include "synthesis.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <vector>

namespace anechoic::detail {

LegChain legChainOf(const std::vector<Joint>& joints, int ankle);

// One cycle of sampled poses, per sample i and foot: the clearance of the foot's lowest point
// (the pivot) above its planted height, the pivot's world position, and the same point's at i + 1.
struct FootSamples {
    std::vector<std::array<double, 2>> clearance;
    std::vector<std::array<Eigen::Vector3d, 2>> from, to;
};
// M x 8: per sample, the world offset of the left then the right ankle (columns 0-5), and of
// their vertical offsets the part that raises a swing foot to the clearance (6, 7). A foot is in stance where
// its pivot is within `band` of the ground and moves less than `slow` over it to the next sample
// (a swing foot skimming the floor is not planted); a swing foot is raised to `clearance` at least.
// Within a stance the pivot is pulled down only by what it floats above `tolerance` (a pin through
// the knee straightens crouched stance legs: the modelled hip and knee flexions move).
Eigen::MatrixXd footLockTable(const FootSamples& samples, int verticalAxis, double band, double slow, double clearance,
                              double tolerance);

// Heel -> toe roll: turns the foot about the ankle (about the horizontal axis across the foot) so
// that its point `point` (world; a toe, not the ankle) rises by `rise` along the vertical axis
// `up` (negative: drops), by at most `maxTurn` radians. The ankle is not a modelled DoF, so this
// leaves the model's flexions alone. Updates rotations[leg.ankle] and the ankle's channels;
// returns how far the point moved (world), so the caller moves the ankle by the rest.
Eigen::Vector3d rollFoot(const std::vector<Joint>& joints, const LegChain& leg, const Eigen::Vector3d& point,
                         double rise, int up, double maxTurn, double* channels,
                         std::vector<Eigen::Quaterniond>& rotations, const std::vector<Eigen::Vector3d>& positions);

// Moves the ankle of `leg` by `offset` (world) on the pose `channels`: hip and knee turned, foot
// orientation kept, written back in each joint's channel order nearest the current angles.
// `locals`, `rotations`, `positions` hold the pose's forward kinematics; rotations are updated
// for the leg's joints only (the caller recomputes what it needs below them).
void moveAnkle(const std::vector<Joint>& joints, const LegChain& leg, const Eigen::Vector3d& offset, double* channels,
               const std::vector<Eigen::Quaterniond>& rotations, const std::vector<Eigen::Vector3d>& positions);

// Row interpolation of a table sampled at phases i / rows, periodic (Catmull-Rom): writes cols values.
void periodicCatmullRom(const Eigen::MatrixXd& table, double phase, double* out);

}  // namespace anechoic::detail
