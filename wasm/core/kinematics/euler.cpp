#include "euler.hpp"

#include "portable_math.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace anechoic {
namespace {

using portable::kPi;
constexpr double kDegToRad = kPi / 180.0;

void checkOrder(const EulerOrder& order) {
    for (int a : order)
        if (a < 0 || a > 2) throw std::invalid_argument("Euler order: axis " + std::to_string(a) + " is not 0, 1 or 2");
    if (order[0] == order[1] || order[1] == order[2] || order[0] == order[2])
        throw std::invalid_argument("Euler order: the three axes must be distinct (Tait-Bryan)");
}

Eigen::Matrix3d axisRotation(int axis, double radians) {
    return Eigen::AngleAxisd(radians, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

// The value nearest to `near` among angle + k 360°.
double nearestTurn(double degrees, double near) { return degrees - 360.0 * std::round((degrees - near) / 360.0); }

}  // namespace

Eigen::Quaterniond eulerToQuaternion(const EulerOrder& order, const Eigen::Vector3d& degrees) {
    checkOrder(order);
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    for (int i = 0; i < 3; ++i)
        q = q * Eigen::Quaterniond(Eigen::AngleAxisd(degrees[i] * kDegToRad, Eigen::Vector3d::Unit(order[i])));
    return q;
}

Eigen::Vector3d quaternionToEuler(const Eigen::Quaterniond& q, const EulerOrder& order,
                                  const Eigen::Vector3d& nearDegrees) {
    checkOrder(order);
    const int i = order[0], j = order[1], k = order[2];
    // +1 for the cyclic orders XYZ, YZX, ZXY, -1 for the others.
    const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
    const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
    // atan2 rather than asin: accurate also next to +-90° where asin loses half the digits.
    const double cosMiddle = std::hypot(R(i, i), R(i, j));
    const double middle = std::atan2(s * R(i, k), cosMiddle);

    Eigen::Vector3d best = Eigen::Vector3d::Zero();
    double bestDistance = -1;
    // The two branches: (a, b, c) and (a + 180°, 180° - b, c + 180°).
    for (int branch = 0; branch < 2; ++branch) {
        const double b = branch == 0 ? middle : kPi - middle;
        double a;
        if (cosMiddle < 1e-7) {
            a = nearDegrees[0] * kDegToRad;  // gimbal lock: only a ± c is determined
        } else {
            a = std::atan2(-s * R(j, k), R(k, k));
            if (branch == 1) a += kPi;
        }
        // The last angle from what remains, so that the composition reproduces R exactly.
        const Eigen::Matrix3d rest = (axisRotation(i, a) * axisRotation(j, b)).transpose() * R;
        const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
        const double c = std::atan2(rest(k2, k1), rest(k1, k1));
        Eigen::Vector3d angles(a / kDegToRad, b / kDegToRad, c / kDegToRad);
        for (int n = 0; n < 3; ++n) angles[n] = nearestTurn(angles[n], nearDegrees[n]);
        const double distance = (angles - nearDegrees).squaredNorm();
        if (bestDistance < 0 || distance < bestDistance) {
            best = angles;
            bestDistance = distance;
        }
    }
    return best;
}

}  // namespace anechoic
