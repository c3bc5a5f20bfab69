// Heading-free gait cycles (detail/heading.hpp).
#include "detail/heading.hpp"

#include "flexion_setting.hpp"

#include <cmath>

namespace anechoic::detail {
namespace {

Eigen::Vector3d axis(int a) { return Eigen::Vector3d::Unit(a); }

double headingOf(const Eigen::Vector3d& v, int vertical) {
    return std::atan2(v[(vertical + 2) % 3], v[(vertical + 1) % 3]);
}

}  // namespace

CarrierTurn carrierTurnOf(const Motion& motion, const SkeletonTrack& track, int carrier, int vertical) {
    CarrierTurn turn;
    turn.carrier = carrier;
    turn.vertical = vertical;
    const Joint& joint = motion.joints[carrier];
    if (joint.parent >= 0 && track.frameCount > 0) turn.parent = track.rotation(0, joint.parent);
    turn.hasRotation = eulerChannels(joint, turn.order, turn.rotationColumns);
    for (std::size_t c = 0; c < joint.channels.size(); ++c)
        if (!isRotation(joint.channels[c]))
            turn.positionColumns[channelAxis(joint.channels[c])] = joint.firstChannel + static_cast<int>(c);
    return turn;
}

double cycleHeading(const CarrierTurn& turn, const SkeletonTrack& track, const JointRoles& roles, int start, int end,
                    int loopPeriod, double minTravel) {
    const auto frameOf = [&](int i) {
        int f = loopPeriod > 0 ? i % loopPeriod : i;
        return std::min(f, track.frameCount - 1);
    };
    Eigen::Vector3d travel = track.position(frameOf(end), turn.carrier) - track.position(frameOf(start), turn.carrier);
    travel[turn.vertical] = 0;
    if (travel.norm() >= minTravel) return headingOf(travel, turn.vertical);
    // Facing = (left hip - right hip) x up, averaged over the cycle.
    const int left = roles[BodyRole::HipL], right = roles[BodyRole::HipR];
    if (left < 0 || right < 0) return headingOf(travel, turn.vertical);
    Eigen::Vector3d facing = Eigen::Vector3d::Zero();
    for (int i = start; i <= end; ++i)
        facing += (track.position(frameOf(i), left) - track.position(frameOf(i), right)).cross(axis(turn.vertical));
    return headingOf(facing, turn.vertical);
}

Eigen::Vector3d carrierAngles(const CarrierTurn& turn, const double* channels) {
    Eigen::Vector3d angles = Eigen::Vector3d::Zero();
    if (turn.hasRotation)
        for (int k = 0; k < 3; ++k) angles[k] = channels[turn.rotationColumns[k]];
    return angles;
}

void turnFrame(const CarrierTurn& turn, double radians, double* channels, const Eigen::Vector3d& hint) {
    // The world turn Y about the vertical, in the carrier's parent frame: P^-1 Y P.
    const Eigen::Quaterniond local(Eigen::AngleAxisd(radians, turn.parent.conjugate() * axis(turn.vertical)));
    if (turn.positionColumns[0] >= 0 && turn.positionColumns[1] >= 0 && turn.positionColumns[2] >= 0) {
        Eigen::Vector3d p;
        for (int a = 0; a < 3; ++a) p[a] = channels[turn.positionColumns[a]];
        p = local * p;
        for (int a = 0; a < 3; ++a) channels[turn.positionColumns[a]] = p[a];
    }
    if (!turn.hasRotation) return;
    const Eigen::Quaterniond q = local * eulerToQuaternion(turn.order, carrierAngles(turn, channels));
    const Eigen::Vector3d angles = quaternionToEuler(q.normalized(), turn.order, hint);
    for (int k = 0; k < 3; ++k) channels[turn.rotationColumns[k]] = angles[k];
}

}  // namespace anechoic::detail
