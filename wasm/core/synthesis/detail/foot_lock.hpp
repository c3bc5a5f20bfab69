// Stance feet locked to the ground (issue #15, item 3): the carrier's path follows the planted
// foot on average (ground_contact.cpp), but within a stance the blended legs still
// move the foot over the ground (double support, hand-over between heel and toe, blends whose
// legs step less than the body travels). Per blend, one cycle of poses is sampled: a foot is in
// stance while its lowest point is within the contact band of its planted height and moves
// slowly over the ground; through a
// stance the offset D that keeps that lowest point (the pivot: heel, then toe) where it was is
// integrated, with D = 0 at touch-down (the foot lands where the pose puts it) and the pivot at
// its planted height or within a quarter of the contact band above it; over the swing D returns smoothly to the next
// touch-down's value, raised to a clearance while the other foot is in stance. A pose moves each ankle by D with a
// closed-form two-bone IK (hip and knee turned, the knee as a hinge, the foot's world orientation
// kept), so every foot point moves by D. A stance foot standing on its ankle does not lift its toes
// again once they came down (heel -> flat -> toe): the foot is turned about the ankle so they stay
// down; the turn returns to none over the swing.
#pragma once

#include "motion.hpp"
#include "synthesis.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <vector>

namespace anechoic::detail {

// Writes a joint's new local rotation into its three rotation channels (the joint must have
// three distinct ones), nearest the current angles, so the channels stay continuous.
void writeLocal(const Joint& joint, const Eigen::Quaterniond& local, double* channels);

// The leg above `ankle` (its parent the knee, the knee's the hip); the knee's hinge axis from the
// knee-flexion DoF among `dofs` whose segment frames are the hip's and the knee's joints.
LegChain legChainOf(const std::vector<Joint>& joints, int ankle, const std::vector<SynthesisDof>& dofs = {});

// One cycle of sampled poses, per sample i and foot: the clearance of the foot's lowest point
// (the pivot) above its planted height, the pivot's world position, and the same point's at i + 1.
// Optionally (empty: the foot is never turned) the toes: the lowest clearance of the foot's points
// other than the ankle joint, and the vector from the ankle to that point.
struct FootSamples {
    // `samples` samples of each, the toes' too when `toes`.
    FootSamples(int samples, bool toes)
        : clearance(samples), from(samples), to(samples), toeClearance(toes ? samples : 0), toe(toes ? samples : 0) {}
    std::vector<std::array<double, 2>> clearance;
    std::vector<std::array<Eigen::Vector3d, 2>> from, to;
    std::vector<std::array<double, 2>> toeClearance;
    std::vector<std::array<Eigen::Vector3d, 2>> toe;
};
// M x 12: per sample, the world offset of the left then the right ankle (columns 0-5), then the
// world turn of the left then the right foot about its ankle (rotation vectors, columns 6-11). A
// foot is in stance where its pivot is within `band` of the ground and moves less than `slow` over
// it to the next sample (a swing foot skimming the floor is not planted), for 1/32 of the cycle at
// least; a swing foot is raised to `clearance` at least.
Eigen::MatrixXd footLockTable(const FootSamples& samples, int verticalAxis, double band, double slow, double clearance);

// Moves the ankle of `leg` by `offset` (world) on the pose `channels`: hip and knee turned (the
// knee about its hinge axis when the leg has one), the foot's world orientation kept, then turned
// by `footTurn` (a world rotation vector), written back in each joint's channel order nearest the
// current angles. `rotations`, `positions` hold the pose's forward kinematics.
void moveAnkle(const std::vector<Joint>& joints, const LegChain& leg, const Eigen::Vector3d& offset, double* channels,
               const std::vector<Eigen::Quaterniond>& rotations, const std::vector<Eigen::Vector3d>& positions,
               const Eigen::Vector3d& footTurn = Eigen::Vector3d::Zero());

// Row interpolation of a table sampled at phases i / rows, periodic (Catmull-Rom): writes cols values.
void periodicCatmullRom(const Eigen::MatrixXd& table, double phase, double* out);

}  // namespace anechoic::detail
