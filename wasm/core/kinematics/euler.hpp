// Euler angles <-> rotations for any BVH rotation-channel order.
//
// A BVH joint's rotation channels compose intrinsically in file order (three.js BVHLoader):
// R = R_{a1}(θ1) R_{a2}(θ2) R_{a3}(θ3). The six Tait-Bryan orders (three distinct axes) can
// represent every rotation; near gimbal lock (|θ2| -> 90°) only θ1 ± θ3 is determined, so the
// decomposition takes θ1 from a hint (the previous or base pose) there and θ3 from the rest,
// which keeps the reconstructed rotation exact.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>

namespace anechoic {

// Axes 0, 1, 2 = X, Y, Z, in composition order. Distinct axes: throws std::invalid_argument otherwise.
using EulerOrder = std::array<int, 3>;

Eigen::Quaterniond eulerToQuaternion(const EulerOrder& order, const Eigen::Vector3d& degrees);

// Angles (degrees) with eulerToQuaternion(order, angles) == q, chosen among all equivalent
// triples (both Tait-Bryan branches, any multiple of 360°) as the one nearest to `nearDegrees`,
// so that angles along a motion stay continuous.
Eigen::Vector3d quaternionToEuler(const Eigen::Quaterniond& q, const EulerOrder& order,
                                  const Eigen::Vector3d& nearDegrees = Eigen::Vector3d::Zero());

}  // namespace anechoic
