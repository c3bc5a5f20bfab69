// Heading-free gait cycles (issue #15, item 6). A corpus like the paper's has actors walking both
// ways along the room; averaging their carrier channels (the root's yaw and path) per style cannot
// give a walk. Each cycle is turned about the vertical so that it heads where the reference trial
// does: the heading is the direction of the carrier's horizontal travel over the cycle, or, for a
// cycle that hardly travels (treadmill, walking on the spot), the direction the hip line faces.
// Only the carrier's channels change; every other joint's channels are local to its parent.
#pragma once

#include "anatomy.hpp"
#include "euler.hpp"
#include "joint_roles.hpp"
#include "motion.hpp"

#include <Eigen/Geometry>

#include <array>

namespace anechoic::detail {

// How the carrier's channels turn about the vertical.
struct CarrierTurn {
    int carrier = 0;
    int vertical = 1;                                            // the file axis that points up
    Eigen::Quaterniond parent = Eigen::Quaterniond::Identity();  // world rotation of the carrier's parent (constant)
    bool hasRotation = false;                                    // three distinct rotation channels
    EulerOrder order{{0, 1, 2}};
    std::array<int, 3> rotationColumns{{-1, -1, -1}};  // frame columns of the rotation channels, in order
    std::array<int, 3> positionColumns{{-1, -1, -1}};  // frame column of the position channel of axis x, y, z
};

CarrierTurn carrierTurnOf(const Motion& motion, const SkeletonTrack& track, int carrier, int vertical);

// Heading (radians about the vertical axis, atan2 of the next two axes' components) of the walk
// over frames start..end (frame i means i % loopPeriod when loopPeriod > 0): the carrier's
// horizontal travel, or the hip line's facing when it travels under minTravel (file units).
double cycleHeading(const CarrierTurn& turn, const SkeletonTrack& track, const JointRoles& roles, int start, int end,
                    int loopPeriod, double minTravel);

// The carrier's channels of one frame (in place) turned by `radians` about the vertical; the
// rotation written back in its channel order nearest `hint` (the previous frame's angles).
void turnFrame(const CarrierTurn& turn, double radians, double* channels, const Eigen::Vector3d& hint);

// The carrier's rotation channels of a frame (degrees, in channel order).
Eigen::Vector3d carrierAngles(const CarrierTurn& turn, const double* channels);

}  // namespace anechoic::detail
