// Joint roles by name presets, by topology, manual edits and the message for what is missing.
#include "bvh.hpp"
#include "joint_roles.hpp"
#include "synthetic_walker.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace anechoic;
using synthetic::kCount;

namespace {

Motion skeletonNamed(const std::vector<std::string>& names) {
    synthetic::Encoding e;
    e.names = names;
    return synthetic::makeWalk(2.0, {}, e);
}

// Expects every model joint to get its role.
void expectAllRoles(const Motion& m) {
    const JointRoles r = findJointRoles(m);
    const std::pair<BodyRole, int> expected[] = {
        {BodyRole::Pelvis, synthetic::Hips},     {BodyRole::Chest, synthetic::Chest},
        {BodyRole::Neck, synthetic::Neck},       {BodyRole::Head, synthetic::Head},
        {BodyRole::Spine, synthetic::Spine},     {BodyRole::ClavicleL, synthetic::ClavL},
        {BodyRole::ClavicleR, synthetic::ClavR}, {BodyRole::ShoulderL, synthetic::ShL},
        {BodyRole::ShoulderR, synthetic::ShR},   {BodyRole::ElbowL, synthetic::ElbL},
        {BodyRole::ElbowR, synthetic::ElbR},     {BodyRole::WristL, synthetic::WrL},
        {BodyRole::WristR, synthetic::WrR},      {BodyRole::HipL, synthetic::HipL},
        {BodyRole::HipR, synthetic::HipR},       {BodyRole::KneeL, synthetic::KneeL},
        {BodyRole::KneeR, synthetic::KneeR},     {BodyRole::AnkleL, synthetic::AnkL},
        {BodyRole::AnkleR, synthetic::AnkR},     {BodyRole::ToeL, synthetic::ToeL},
        {BodyRole::ToeR, synthetic::ToeR},
    };
    for (const auto& [role, joint] : expected)
        EXPECT_EQ(r[role], joint) << roleName(role) << " got " << (r[role] >= 0 ? m.joints[r[role]].name : "nothing");
}

}  // namespace

TEST(JointRoles, NamePresets) {
    expectAllRoles(skeletonNamed(synthetic::bandaiNames()));
    // Mixamo / AnimatedDrawings, with a namespace prefix.
    std::vector<std::string> mixamo = {
        "Hips",        "Spine",    "Spine2",        "Neck",       "Head",         "LeftShoulder", "LeftArm",
        "LeftForeArm", "LeftHand", "RightShoulder", "RightArm",   "RightForeArm", "RightHand",    "LeftUpLeg",
        "LeftLeg",     "LeftFoot", "LeftToeBase",   "RightUpLeg", "RightLeg",     "RightFoot",    "RightToeBase"};
    for (std::string& n : mixamo) n = "mixamorig:" + n;
    expectAllRoles(skeletonNamed(mixamo));
    // CMU-like L*/R* and Left*/Right* with "Collar": shoulder is then the upper arm.
    expectAllRoles(skeletonNamed(
        {"Hips",      "LowerBack", "Chest",       "Neck",          "Head",       "LeftCollar", "LeftShoulder",
         "LeftElbow", "LeftWrist", "RightCollar", "RightShoulder", "RightElbow", "RightWrist", "LHip",
         "LKnee",     "LAnkle",    "LToe",        "RHip",          "RKnee",      "RAnkle",     "RToe"}));
    // *_l / *_r, lower case, Blender's .L/.R.
    expectAllRoles(
        skeletonNamed({"pelvis",     "spine_01", "spine_03",   "neck_01",    "head",       "clavicle_l", "upperarm_l",
                       "lowerarm_l", "hand_l",   "clavicle_r", "upperarm_r", "lowerarm_r", "hand_r",     "thigh.L",
                       "shin.L",     "foot.L",   "toe.L",      "thigh.R",    "shin.R",     "foot.R",     "toe.R"}));
}

TEST(JointRoles, TopologyWhenNamesSayNothing) {
    std::vector<std::string> anonymous;
    for (int i = 0; i < kCount; ++i) anonymous.push_back("j" + std::to_string(i));
    // Left and right come from the walking direction (the walker goes to +Z, left is +X).
    expectAllRoles(skeletonNamed(anonymous));
}

TEST(JointRoles, EditsAndMissingMessage) {
    std::vector<std::string> names = synthetic::bandaiNames();
    names[synthetic::KneeR] = "Mystery";
    names[synthetic::AnkR] = "Enigma";
    names[synthetic::ToeR] = "Riddle";
    names[synthetic::HipR] = "Puzzle";
    const Motion m = skeletonNamed(names);
    JointRoles roles = findJointRoles(m);
    EXPECT_FALSE(roles.has(BodyRole::KneeR));
    const std::string message = missingRolesMessage(roles, m, requiredGaitRoles());
    EXPECT_NE(message.find("hip_r"), std::string::npos) << message;
    EXPECT_NE(message.find("knee_r"), std::string::npos) << message;
    EXPECT_NE(message.find("ankle_r"), std::string::npos) << message;
    EXPECT_NE(message.find("Mystery"), std::string::npos) << message;  // lists the joints to choose from
    assignRole(roles, m, BodyRole::HipR, "Puzzle");
    assignRole(roles, m, BodyRole::KneeR, "Mystery");
    assignRole(roles, m, BodyRole::AnkleR, "Enigma");
    EXPECT_EQ(roles.source[static_cast<int>(BodyRole::KneeR)], RoleSource::User);
    EXPECT_EQ(missingRolesMessage(roles, m, requiredGaitRoles()), "");
    EXPECT_THROW(assignRole(roles, m, BodyRole::KneeR, "NoSuchJoint"), std::invalid_argument);
    BodyRole parsed;
    ASSERT_TRUE(roleFromName("knee_r", parsed));
    EXPECT_EQ(parsed, BodyRole::KneeR);
    EXPECT_FALSE(roleFromName("kneecap", parsed));
}

TEST(JointRolesRealData, EveryRealWalkIsMappedCompletely) {
    const std::string dir = ANECHOIC_SHARED_DATA;
    const std::pair<std::string, std::vector<std::string>> files[] = {
        {dir + "/bandai-d1-walk/dataset-1_walk_normal_001.bvh",
         {"Hips", "Chest", "Shoulder_L", "UpperArm_L", "LowerLeg_R"}},
        {dir + "/bvh-edge/real/mixed_eol__cmu_walk_120fps__bvh-matlab_walk.bvh",
         {"Hips", "Spine1", "LeftShoulder", "LeftArm", "RightLeg"}},
        {dir + "/bvh-edge/real/mixed_rot_orders_XYZ_YXZ__animated_drawings_fair1_zombie.bvh",
         {"Hips", "Spine3", "LeftShoulder", "LeftArm", "RightLeg"}},
        {dir + "/bvh-edge/real/6ch_all_joints__24fps__walk-cycle_creativeinquiry.bvh",
         {"Hips", "Chest", "LeftCollar", "LeftShoulder", "RightKnee"}},
    };
    if (!std::ifstream(files[0].first)) GTEST_SKIP() << "shared data not found at " << dir;
    for (const auto& [path, expected] : files) {
        std::ifstream in(path, std::ios::binary);
        std::ostringstream s;
        s << in.rdbuf();
        const Motion m = readBvh(s.str(), path);
        const JointRoles r = findJointRoles(m);
        const BodyRole roles[] = {BodyRole::Pelvis, BodyRole::Chest, BodyRole::ClavicleL, BodyRole::ShoulderL,
                                  BodyRole::KneeR};
        for (int i = 0; i < 5; ++i) {
            ASSERT_TRUE(r.has(roles[i])) << path << " " << roleName(roles[i]);
            EXPECT_EQ(m.joints[r[roles[i]]].name, expected[i]) << path << " " << roleName(roles[i]);
        }
        std::vector<BodyRole> all;
        for (int k = 0; k < kBodyRoleCount; ++k)
            if (roleAt(k) != BodyRole::ToeL && roleAt(k) != BodyRole::ToeR) all.push_back(roleAt(k));
        EXPECT_EQ(missingRolesMessage(r, m, all), "") << path;
    }
}
