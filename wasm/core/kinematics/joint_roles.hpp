// Which joint of a skeleton plays which anatomical role (pelvis, left knee, ...).
//
// Found by names first (presets for the naming schemes of Bandai, CMU, AnimatedDrawings /
// Mixamo, generic Left*/Right*, *_L/*_R, L*/R*, "mixamorig:" and similar prefixes), then
// completed by topology (the knee is the joint between hip and ankle, the chest is where the
// arms branch, ...). The result is a plain editable mapping: the app shows it and the user
// may reassign any role by joint name.
#pragma once

#include "motion.hpp"

#include <array>
#include <string>
#include <vector>

namespace anechoic {

enum class BodyRole : int {
    Pelvis,
    Spine,
    Chest,
    Neck,
    Head,
    ClavicleL,
    ClavicleR,
    ShoulderL,
    ShoulderR,
    ElbowL,
    ElbowR,
    WristL,
    WristR,
    HipL,
    HipR,
    KneeL,
    KneeR,
    AnkleL,
    AnkleR,
    ToeL,
    ToeR,
};
constexpr int kBodyRoleCount = 21;

// "pelvis", "clavicle_l", "knee_r", ...: the names used by the app, the CLI and the bindings.
const char* roleName(BodyRole role);
// The role with that name; false when there is none.
bool roleFromName(const std::string& name, BodyRole& role);
inline BodyRole roleAt(int index) { return static_cast<BodyRole>(index); }

enum class RoleSource : int { None, Name, Topology, User };
const char* roleSourceName(RoleSource source);

struct JointRoles {
    std::array<int, kBodyRoleCount> joint;  // index into Motion::joints, -1 when not found
    std::array<RoleSource, kBodyRoleCount> source;
    JointRoles() {
        joint.fill(-1);
        source.fill(RoleSource::None);
    }

    int operator[](BodyRole role) const { return joint[static_cast<int>(role)]; }
    bool has(BodyRole role) const { return (*this)[role] >= 0; }
};

// Names first, topology second. Never throws; roles it cannot find stay -1.
JointRoles findJointRoles(const Motion& motion);

// Manual edit: gives `role` to the joint called `jointName` (an empty name clears the role).
// Throws std::invalid_argument naming the joint when the skeleton has no such joint.
void assignRole(JointRoles& roles, const Motion& motion, BodyRole role, const std::string& jointName);

// The roles gait analysis and the joint angles cannot do without.
const std::vector<BodyRole>& requiredGaitRoles();
std::vector<BodyRole> missingRoles(const JointRoles& roles, const std::vector<BodyRole>& required);
// "" when nothing is missing, else e.g. "no joint found for: knee_l, knee_r (joints: Hips, ...)".
std::string missingRolesMessage(const JointRoles& roles, const Motion& motion, const std::vector<BodyRole>& required);

}  // namespace anechoic
