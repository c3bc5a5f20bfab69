// Foundation: the core links Eigen and KissFFT, parses a BVH and runs forward kinematics.
#include "bvh.hpp"
#include "fourier.hpp"
#include "pca.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace anechoic;

namespace {
const char* const kTwoBones = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Knee
  {
    OFFSET 0 -10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 -10 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.5
0 90 0 0 0 0 0 0 0
5 90 0 90 0 0 0 0 90
)";
}  // namespace

TEST(Foundation, ParsesHierarchyAndFrames) {
    const Motion motion = readBvh(kTwoBones, "two.bvh");
    ASSERT_EQ(motion.joints.size(), 2u);
    EXPECT_EQ(motion.joints[1].name, "Knee");
    EXPECT_EQ(motion.joints[1].parent, 0);
    EXPECT_EQ(motion.channelCount, 9);
    EXPECT_EQ(motion.frameCount, 2);
    EXPECT_DOUBLE_EQ(motion.frameTime, 0.5);
    EXPECT_DOUBLE_EQ(motion.frame(1)[0], 5.0);
    ASSERT_EQ(motion.endSites.size(), 1u);
    EXPECT_EQ(motion.endSites[0].parent, 1);
}

TEST(Foundation, ForwardKinematicsRotatesChildren) {
    const Motion motion = readBvh(kTwoBones, "two.bvh");
    const Pose rest = forwardKinematics(motion, 0);
    EXPECT_NEAR(rest.positions[1].y(), 80.0, 1e-12);
    // Frame 1: root Z rotation of 90 deg turns the -Y bone to +X.
    const Pose turned = forwardKinematics(motion, 1);
    EXPECT_NEAR(turned.positions[1].x(), 15.0, 1e-12);
    EXPECT_NEAR(turned.positions[1].y(), 90.0, 1e-12);
    EXPECT_THROW(forwardKinematics(motion, 2), std::out_of_range);
    // End site after the joints: frame 1, the knee's 90 deg Y turn leaves its -Y bone along +X.
    const std::vector<double> all = allJointAndEndSitePositions(motion);
    ASSERT_EQ(all.size(), 2u * 3u * 3u);
    EXPECT_NEAR(all[9 + 6 + 0], 25.0, 1e-12);
    EXPECT_NEAR(all[9 + 6 + 1], 90.0, 1e-12);
}

TEST(Foundation, BrokenFileNamesLineAndColumn) {
    const std::string broken = std::string(kTwoBones).replace(std::string(kTwoBones).find("5 90"), 1, "x");
    const BvhParseResult result = parseBvh(broken, "broken.bvh");
    EXPECT_FALSE(result.ok());
    ASSERT_FALSE(result.diagnostics.empty());
    const Diagnostic& d = result.diagnostics.back();
    EXPECT_EQ(d.severity, Severity::Error);
    EXPECT_EQ(d.line, 20);
    EXPECT_EQ(d.column, 1);
    EXPECT_EQ(d.file, "broken.bvh");
    EXPECT_NE(d.message.find("not a number"), std::string::npos) << d.message;
}

TEST(Foundation, WriterRoundTrips) {
    const Motion motion = readBvh(kTwoBones, "two.bvh");
    const Motion again = readBvh(writeBvh(motion), "again.bvh");
    EXPECT_EQ(again.frames, motion.frames);
    EXPECT_EQ(again.joints.size(), motion.joints.size());
}

TEST(Foundation, KissFftFractionalDelayMatchesAnalyticShift) {
    const int n = 64;
    const double delay = 3.25;
    std::vector<double> signal(n), expected(n);
    for (int t = 0; t < n; ++t) {
        const double w = 2 * M_PI / n;
        signal[t] = std::sin(w * t) + 0.5 * std::cos(3 * w * t);
        expected[t] = std::sin(w * (t - delay)) + 0.5 * std::cos(3 * w * (t - delay));
    }
    const std::vector<double> delayed = circularDelay(signal, delay);
    for (int t = 0; t < n; ++t) EXPECT_NEAR(delayed[t], expected[t], 1e-12);
    const std::vector<double> back = inverseRealFft(realFft(signal), n);
    for (int t = 0; t < n; ++t) EXPECT_NEAR(back[t], signal[t], 1e-12);
}

TEST(Foundation, PcaIsTheSvdOptimumAndExactAtFullRank) {
    std::mt19937 rng(7);
    std::normal_distribution<double> normal;
    Eigen::MatrixXd X(20, 50);
    for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = normal(rng);
    const PcaResult two = pca(X, 2);
    const Eigen::VectorXd s = two.singularValues;
    const double expected = s.tail(s.size() - 2).squaredNorm() / s.squaredNorm();
    EXPECT_NEAR(1.0 - two.vaf, expected, 1e-12);
    EXPECT_NEAR(pca(X, 20).vaf, 1.0, 1e-12);
    EXPECT_THROW(pca(X, 0), std::invalid_argument);
}
