// Euler angles <-> quaternions for all six BVH rotation orders: round trips from random
// rotations, agreement with the BVH composition (motion.hpp's localRotation), the branch nearest
// to a hint, and exact reconstruction at and near gimbal lock.
#include "euler.hpp"
#include "motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace anechoic;

namespace {

const EulerOrder kOrders[6] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

// Uniform in [lo, hi) from the raw 64-bit draws (portable, unlike std::uniform_real_distribution).
double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * (rng() >> 11) * 0x1.0p-53; }

double rotationDistance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) { return a.angularDistance(b); }

}  // namespace

TEST(Euler, MatchesTheBvhChannelComposition) {
    for (const EulerOrder& order : kOrders) {
        Joint joint;
        const ChannelType types[3] = {ChannelType::Xrotation, ChannelType::Yrotation, ChannelType::Zrotation};
        for (int a : order) joint.channels.push_back(types[a]);
        const double values[3] = {25.0, -40.0, 70.0};
        EXPECT_LT(
            rotationDistance(eulerToQuaternion(order, Eigen::Vector3d(25, -40, 70)), localRotation(joint, values)),
            1e-14);
    }
}

TEST(Euler, RoundTripsRandomRotationsInEveryOrder) {
    std::mt19937_64 rng(7);
    for (const EulerOrder& order : kOrders) {
        for (int i = 0; i < 2000; ++i) {
            const Eigen::Quaterniond q(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1),
                                       uniform(rng, -1, 1));
            const Eigen::Vector3d angles = quaternionToEuler(q.normalized(), order);
            EXPECT_LT(rotationDistance(eulerToQuaternion(order, angles), q.normalized()), 1e-12);
            EXPECT_LE(std::abs(angles[1]), 180.0 + 1e-9);
        }
    }
}

TEST(Euler, RecoversTheAnglesWithinTheirPrincipalRange) {
    std::mt19937_64 rng(8);
    for (const EulerOrder& order : kOrders) {
        for (int i = 0; i < 500; ++i) {
            const Eigen::Vector3d angles(uniform(rng, -179, 179), uniform(rng, -89, 89), uniform(rng, -179, 179));
            const Eigen::Vector3d back =
                quaternionToEuler(eulerToQuaternion(order, angles), order, Eigen::Vector3d::Zero());
            // The other branch (a+180, 180-b, c+180) may be nearer to 0; both are the same rotation,
            // and the one returned must be the nearer of the two.
            const Eigen::Vector3d other(angles[0] - 180.0 * (angles[0] > 0 ? 1 : -1),
                                        (angles[1] > 0 ? 180.0 : -180.0) - angles[1],
                                        angles[2] - 180.0 * (angles[2] > 0 ? 1 : -1));
            const Eigen::Vector3d expected = angles.squaredNorm() <= other.squaredNorm() ? angles : other;
            EXPECT_LT((back - expected).cwiseAbs().maxCoeff(), 1e-8) << "order " << order[0] << order[1] << order[2];
        }
    }
}

TEST(Euler, StaysNearTheHintAcrossTurns) {
    // Angles far outside (-180, 180] come back as given when the hint is near them: continuity
    // of channels along a motion.
    for (const EulerOrder& order : kOrders) {
        const Eigen::Vector3d angles(400.0, 30.0, -250.0);
        const Eigen::Vector3d back =
            quaternionToEuler(eulerToQuaternion(order, angles), order, Eigen::Vector3d(395, 28, -245));
        EXPECT_LT((back - angles).cwiseAbs().maxCoeff(), 1e-8);
    }
}

TEST(Euler, ExactAtAndNearGimbalLock) {
    for (const EulerOrder& order : kOrders) {
        for (double middle : {90.0, -90.0, 89.9999999, -89.99999, 90.00001, 89.99}) {
            const Eigen::Vector3d angles(35.0, middle, -20.0);
            const Eigen::Quaterniond q = eulerToQuaternion(order, angles);
            const Eigen::Vector3d hint(34.0, middle, -21.0);
            const Eigen::Vector3d back = quaternionToEuler(q, order, hint);
            // Next to the lock the first angle rests on cos(middle) ~ 1e-9: rounding, not method.
            EXPECT_LT(rotationDistance(eulerToQuaternion(order, back), q), 1e-9) << middle;
            EXPECT_TRUE(back.allFinite());
            // The rotation is reproduced and the angles stay next to the hint (no jump of 180°).
            EXPECT_LT((back - hint).cwiseAbs().maxCoeff(), 5.0)
                << "order " << order[0] << order[1] << order[2] << " middle " << middle;
        }
    }
}

TEST(Euler, RefusesRepeatedAxes) {
    EXPECT_THROW(eulerToQuaternion({0, 1, 0}, Eigen::Vector3d::Zero()), std::invalid_argument);
    EXPECT_THROW(quaternionToEuler(Eigen::Quaterniond::Identity(), {2, 2, 1}), std::invalid_argument);
    EXPECT_THROW(quaternionToEuler(Eigen::Quaterniond::Identity(), {0, 1, 3}), std::invalid_argument);
}
