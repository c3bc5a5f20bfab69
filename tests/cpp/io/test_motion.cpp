// Motion: a BVH parses into joints and frames, forward kinematics rotates children, the writer round-trips.
#include "bvh.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

TEST(Motion, ParsesHierarchyAndFrames) {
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

TEST(Motion, ForwardKinematicsRotatesChildren) {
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

TEST(Motion, BrokenFileNamesLineAndColumn) {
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

TEST(Motion, WriterRoundTrips) {
    const Motion motion = readBvh(kTwoBones, "two.bvh");
    const Motion again = readBvh(writeBvh(motion), "again.bvh");
    EXPECT_EQ(again.frames, motion.frames);
    EXPECT_EQ(again.joints.size(), motion.joints.size());
}
