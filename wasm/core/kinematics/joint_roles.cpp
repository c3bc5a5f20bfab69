#include "joint_roles.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace anechoic {
namespace {

const char* const kRoleNames[kBodyRoleCount] = {
    "pelvis",     "spine",      "chest",   "neck",    "head",    "clavicle_l", "clavicle_r",
    "shoulder_l", "shoulder_r", "elbow_l", "elbow_r", "wrist_l", "wrist_r",    "hip_l",
    "hip_r",      "knee_l",     "knee_r",  "ankle_l", "ankle_r", "toe_l",      "toe_r"};

enum class Side { None, Left, Right };

// A name without namespace prefixes ("mixamorig:", "Character1|"), split into side and base.
struct NameParts {
    Side side = Side::None;
    std::string base;  // lower case, letters and digits only
};

std::string lowerAlnum(const std::string& s) {
    std::string out;
    for (char c : s)
        if (std::isalnum(static_cast<unsigned char>(c)))
            out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

bool isSeparator(char c) { return c == '_' || c == '.' || c == ' ' || c == '-'; }
bool isUpper(char c) { return std::isupper(static_cast<unsigned char>(c)) != 0; }
bool isLower(char c) { return std::islower(static_cast<unsigned char>(c)) != 0; }

// Base names that may follow a bare one-letter side prefix ("lhip", "rknee").
bool isLimbBase(const std::string& base);

NameParts splitName(std::string name) {
    const std::size_t colon = name.find_last_of(":|");
    if (colon != std::string::npos) name = name.substr(colon + 1);
    std::string lower;
    for (char c : name) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    NameParts parts;
    const std::size_t n = name.size();
    auto take = [&](Side side, std::size_t from, std::size_t count) {
        parts.side = side;
        parts.base = lowerAlnum(name.substr(from, count));
        return parts;
    };
    if (lower.rfind("left", 0) == 0) return take(Side::Left, 4, std::string::npos);
    if (lower.rfind("right", 0) == 0) return take(Side::Right, 5, std::string::npos);
    if (n > 4 && lower.compare(n - 4, 4, "left") == 0) return take(Side::Left, 0, n - 4);
    if (n > 5 && lower.compare(n - 5, 5, "right") == 0) return take(Side::Right, 0, n - 5);
    if (n > 2 && isSeparator(name[n - 2]) && (lower[n - 1] == 'l' || lower[n - 1] == 'r'))
        return take(lower[n - 1] == 'l' ? Side::Left : Side::Right, 0, n - 2);
    if (n > 2 && isSeparator(name[1]) && (lower[0] == 'l' || lower[0] == 'r'))
        return take(lower[0] == 'l' ? Side::Left : Side::Right, 2, std::string::npos);
    // CMU style "LHipJoint", "RThumb".
    if (n > 2 && (name[0] == 'L' || name[0] == 'R') && isUpper(name[1]))
        return take(name[0] == 'L' ? Side::Left : Side::Right, 1, std::string::npos);
    // "ShoulderL", "kneeR".
    if (n > 2 && (name[n - 1] == 'L' || name[n - 1] == 'R') && isLower(name[n - 2]))
        return take(name[n - 1] == 'L' ? Side::Left : Side::Right, 0, n - 1);
    // "lhip", "relbow".
    if (n > 1 && (lower[0] == 'l' || lower[0] == 'r') && isLimbBase(lowerAlnum(name.substr(1))))
        return take(lower[0] == 'l' ? Side::Left : Side::Right, 1, std::string::npos);
    parts.base = lowerAlnum(name);
    return parts;
}

// Exact base names per limb role, strongest first. "shoulder" is ambiguous (clavicle in
// Bandai/CMU/Mixamo, upper arm where a "collar" exists) and is resolved separately.
struct Keywords {
    int leftRole;  // the left role; the right one is leftRole + 1
    std::vector<std::string> names;
};
const std::vector<Keywords>& limbKeywords() {
    static const std::vector<Keywords> table = {
        {static_cast<int>(BodyRole::HipL), {"upleg", "upperleg", "thigh", "femur", "uleg", "hip"}},
        {static_cast<int>(BodyRole::KneeL),
         {"leg", "lowerleg", "lowleg", "loleg", "knee", "shin", "calf", "tibia", "shank"}},
        {static_cast<int>(BodyRole::AnkleL), {"foot", "ankle"}},
        {static_cast<int>(BodyRole::ToeL), {"toebase", "toe", "toes", "ball", "toe0"}},
        {static_cast<int>(BodyRole::ClavicleL), {"collar", "clavicle", "collarbone"}},
        {static_cast<int>(BodyRole::ShoulderL), {"upperarm", "uparm", "arm", "humerus"}},
        {static_cast<int>(BodyRole::ElbowL), {"forearm", "lowerarm", "lowarm", "loarm", "elbow"}},
        {static_cast<int>(BodyRole::WristL), {"hand", "wrist"}},
    };
    return table;
}

bool isLimbBase(const std::string& base) {
    if (base == "shoulder") return true;
    for (const Keywords& k : limbKeywords())
        if (std::find(k.names.begin(), k.names.end(), base) != k.names.end()) return true;
    return false;
}

int depthOf(const Motion& m, int j) {
    int d = 0;
    for (; j >= 0; j = m.joints[j].parent) ++d;
    return d;
}
bool isAncestor(const Motion& m, int ancestor, int j) {
    for (; j >= 0; j = m.joints[j].parent)
        if (j == ancestor) return true;
    return false;
}
int commonAncestor(const Motion& m, int a, int b) {
    for (int x = a; x >= 0; x = m.joints[x].parent)
        if (isAncestor(m, x, b)) return x;
    return -1;
}
std::vector<int> childrenOf(const Motion& m, int j) {
    std::vector<int> out;
    for (std::size_t i = 0; i < m.joints.size(); ++i)
        if (m.joints[i].parent == j) out.push_back(static_cast<int>(i));
    return out;
}
// The child of `ancestor` on the path down to `descendant`.
int childTowards(const Motion& m, int ancestor, int descendant) {
    for (int x = descendant; x >= 0; x = m.joints[x].parent)
        if (m.joints[x].parent == ancestor) return x;
    return -1;
}
int subtreeSize(const Motion& m, int j) {
    int count = 0;
    for (std::size_t i = 0; i < m.joints.size(); ++i)
        if (isAncestor(m, j, static_cast<int>(i))) ++count;
    return count;
}

void setIfFree(JointRoles& roles, BodyRole role, int joint, RoleSource source) {
    const int r = static_cast<int>(role);
    if (joint < 0 || roles.joint[r] >= 0) return;
    roles.joint[r] = joint;
    roles.source[r] = source;
}

// Assigns the shallowest joint whose base name is exactly one of the keywords.
void matchByNames(const Motion& m, JointRoles& roles) {
    std::vector<NameParts> parts;
    for (const Joint& j : m.joints) parts.push_back(splitName(j.name));
    auto shallowest = [&](Side side, const std::vector<std::string>& names) {
        int best = -1;
        for (const std::string& name : names) {
            for (std::size_t i = 0; i < parts.size(); ++i) {
                if (parts[i].side != side || parts[i].base != name) continue;
                const int j = static_cast<int>(i);
                if (best < 0 || depthOf(m, j) < depthOf(m, best)) best = j;
            }
            if (best >= 0) return best;
        }
        return best;
    };
    for (const Keywords& k : limbKeywords()) {
        setIfFree(roles, roleAt(k.leftRole), shallowest(Side::Left, k.names), RoleSource::Name);
        setIfFree(roles, roleAt(k.leftRole + 1), shallowest(Side::Right, k.names), RoleSource::Name);
    }
    for (Side side : {Side::Left, Side::Right}) {
        const int offset = side == Side::Left ? 0 : 1;
        const int shoulder = shallowest(side, {"shoulder"});
        if (shoulder < 0) continue;
        const BodyRole upperArm = roleAt(static_cast<int>(BodyRole::ShoulderL) + offset);
        const BodyRole clavicle = roleAt(static_cast<int>(BodyRole::ClavicleL) + offset);
        if (!roles.has(upperArm))
            setIfFree(roles, upperArm, shoulder, RoleSource::Name);
        else if (roles[upperArm] != shoulder)
            setIfFree(roles, clavicle, shoulder, RoleSource::Name);
    }
    setIfFree(roles, BodyRole::Pelvis, shallowest(Side::None, {"hips", "pelvis", "hip", "root"}), RoleSource::Name);
    setIfFree(roles, BodyRole::Neck, shallowest(Side::None, {"neck", "neck1", "neck01"}), RoleSource::Name);
    setIfFree(roles, BodyRole::Head, shallowest(Side::None, {"head"}), RoleSource::Name);
    setIfFree(roles, BodyRole::Chest, shallowest(Side::None, {"chest", "upperchest", "thorax", "spine2", "spine3"}),
              RoleSource::Name);
}

double offsetLength(const Motion& m, int j) { return m.joints[j].offset.norm(); }

// Fills roles the names missed from the shape of the hierarchy.
void completeByTopology(const Motion& m, JointRoles& roles) {
    const RoleSource topo = RoleSource::Topology;
    for (int offset : {0, 1}) {
        auto role = [&](BodyRole left) { return roleAt(static_cast<int>(left) + offset); };
        auto between = [&](BodyRole upper, BodyRole middle, BodyRole lower) {
            if (roles.has(middle) || !roles.has(upper) || !roles.has(lower)) return;
            std::vector<int> path;  // strictly between lower and upper, bottom up
            for (int x = m.joints[roles[lower]].parent; x >= 0 && x != roles[upper]; x = m.joints[x].parent)
                path.push_back(x);
            if (!path.empty() && isAncestor(m, roles[upper], roles[lower]))
                setIfFree(roles, middle, path[path.size() / 2], topo);
        };
        auto firstChild = [&](BodyRole of, BodyRole child) {
            if (!roles.has(of) || roles.has(child)) return;
            const std::vector<int> kids = childrenOf(m, roles[of]);
            if (kids.size() == 1) setIfFree(roles, child, kids[0], topo);
        };
        auto parentOf = [&](BodyRole of, BodyRole parent) {
            if (roles.has(of) && !roles.has(parent)) setIfFree(roles, parent, m.joints[roles[of]].parent, topo);
        };
        between(role(BodyRole::HipL), role(BodyRole::KneeL), role(BodyRole::AnkleL));
        parentOf(role(BodyRole::KneeL), role(BodyRole::HipL));
        firstChild(role(BodyRole::KneeL), role(BodyRole::AnkleL));
        firstChild(role(BodyRole::AnkleL), role(BodyRole::ToeL));
        between(role(BodyRole::ShoulderL), role(BodyRole::ElbowL), role(BodyRole::WristL));
        parentOf(role(BodyRole::ElbowL), role(BodyRole::ShoulderL));
        firstChild(role(BodyRole::ElbowL), role(BodyRole::WristL));
    }
    const bool bothClavicles = roles.has(BodyRole::ClavicleL) && roles.has(BodyRole::ClavicleR);
    const bool bothShoulders = roles.has(BodyRole::ShoulderL) && roles.has(BodyRole::ShoulderR);
    // The chest is where the arms branch; a clavicle is the shoulder's parent below it.
    if (bothShoulders) {
        const int branch = bothClavicles ? commonAncestor(m, roles[BodyRole::ClavicleL], roles[BodyRole::ClavicleR])
                                         : commonAncestor(m, roles[BodyRole::ShoulderL], roles[BodyRole::ShoulderR]);
        if (branch >= 0 && roles[BodyRole::Chest] != branch) {
            roles.joint[static_cast<int>(BodyRole::Chest)] = branch;
            roles.source[static_cast<int>(BodyRole::Chest)] = topo;
        }
        for (int offset : {0, 1}) {
            const BodyRole shoulder = roleAt(static_cast<int>(BodyRole::ShoulderL) + offset);
            const int parent = m.joints[roles[shoulder]].parent;
            if (parent >= 0 && parent != branch && isAncestor(m, branch, parent))
                setIfFree(roles, roleAt(static_cast<int>(BodyRole::ClavicleL) + offset), parent, topo);
        }
    }
    if (roles.has(BodyRole::HipL) && roles.has(BodyRole::HipR)) {
        const int hips = commonAncestor(m, roles[BodyRole::HipL], roles[BodyRole::HipR]);
        if (hips >= 0 && roles[BodyRole::Pelvis] != hips) {
            roles.joint[static_cast<int>(BodyRole::Pelvis)] = hips;
            roles.source[static_cast<int>(BodyRole::Pelvis)] = topo;
        }
    }
    if (roles.has(BodyRole::Pelvis) && roles.has(BodyRole::Chest) &&
        isAncestor(m, roles[BodyRole::Pelvis], roles[BodyRole::Chest]) &&
        roles[BodyRole::Pelvis] != roles[BodyRole::Chest])
        setIfFree(roles, BodyRole::Spine, childTowards(m, roles[BodyRole::Pelvis], roles[BodyRole::Chest]), topo);
    if (roles.has(BodyRole::Chest) && roles.has(BodyRole::Head) && !roles.has(BodyRole::Neck) &&
        isAncestor(m, roles[BodyRole::Chest], roles[BodyRole::Head]) && roles[BodyRole::Chest] != roles[BodyRole::Head])
        setIfFree(roles, BodyRole::Neck, childTowards(m, roles[BodyRole::Chest], roles[BodyRole::Head]), topo);
}

// The chain below `start` following single children; stops at branches and leaves.
std::vector<int> chainFrom(const Motion& m, int start) {
    std::vector<int> chain;
    for (int x = start; x >= 0;) {
        chain.push_back(x);
        const std::vector<int> kids = childrenOf(m, x);
        if (kids.empty()) break;
        // Through a branch (fingers, thumbs): the child with the largest subtree continues the limb.
        x = *std::max_element(kids.begin(), kids.end(),
                              [&](int a, int b) { return subtreeSize(m, a) < subtreeSize(m, b); });
        if (kids.size() > 1) {
            chain.push_back(x);
            break;
        }
    }
    return chain;
}
std::vector<int> nonZeroLinks(const Motion& m, const std::vector<int>& chain, std::size_t skipFirst) {
    std::vector<int> out;
    for (std::size_t i = skipFirst; i < chain.size(); ++i)
        if (offsetLength(m, chain[i]) > 1e-9) out.push_back(chain[i]);
    return out;
}

// Rest pose: every rotation zero, so global positions are sums of offsets.
Eigen::Vector3d restPosition(const Motion& m, int j) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (; j >= 0; j = m.joints[j].parent) p += m.joints[j].offset;
    return p;
}

// Names failed for the limbs: pelvis = the first joint with three branches (two legs and the
// spine), chest = the first three-way branch above it (two arms and the neck). Left and right
// come from the direction of travel (left = up x forward), or the rest pose's toes.
void assignByShape(const Motion& m, JointRoles& roles) {
    int pelvis = -1;
    for (std::size_t i = 0; i < m.joints.size() && pelvis < 0; ++i)
        if (childrenOf(m, static_cast<int>(i)).size() >= 3) pelvis = static_cast<int>(i);
    if (pelvis < 0) return;
    std::vector<int> branches = childrenOf(m, pelvis);
    int chest = -1, spineChild = -1;
    for (int b : branches) {
        for (std::size_t i = 0; i < m.joints.size(); ++i) {
            const int j = static_cast<int>(i);
            if (isAncestor(m, b, j) && childrenOf(m, j).size() >= 3 &&
                (chest < 0 || depthOf(m, j) < depthOf(m, chest))) {
                chest = j;
                spineChild = b;
            }
        }
    }
    if (chest < 0) return;
    std::vector<int> legs;
    for (int b : branches)
        if (b != spineChild) legs.push_back(b);
    std::sort(legs.begin(), legs.end(), [&](int a, int b) { return subtreeSize(m, a) > subtreeSize(m, b); });
    std::vector<int> upper = childrenOf(m, chest);
    std::sort(upper.begin(), upper.end(), [&](int a, int b) { return subtreeSize(m, a) > subtreeSize(m, b); });
    if (legs.size() < 2 || upper.size() < 3) return;
    const std::vector<int> leg[2] = {nonZeroLinks(m, chainFrom(m, legs[0]), 0),
                                     nonZeroLinks(m, chainFrom(m, legs[1]), 0)};
    const std::vector<int> armChain[2] = {chainFrom(m, upper[0]), chainFrom(m, upper[1])};
    if (leg[0].size() < 3 || leg[1].size() < 3) return;

    // Which leg is the left one: positions over the clip against left = up x forward.
    int leftIndex = 0;
    if (m.frameCount > 1) {
        const Pose first = forwardKinematics(m, 0), last = forwardKinematics(m, m.frameCount - 1);
        const Eigen::Vector3d up = (first.positions[chest] - first.positions[pelvis]).normalized();
        Eigen::Vector3d travel = last.positions[pelvis] - first.positions[pelvis];
        travel -= travel.dot(up) * up;
        const Eigen::Vector3d across = first.positions[leg[0][0]] - first.positions[leg[1][0]];
        if (travel.norm() > 2 * across.norm())
            leftIndex = across.dot(up.cross(travel)) > 0 ? 0 : 1;
        else {
            const Eigen::Vector3d restUp = restPosition(m, chest) - restPosition(m, pelvis);
            const Eigen::Vector3d restAcross = restPosition(m, leg[0][0]) - restPosition(m, leg[1][0]);
            const Eigen::Vector3d restForward = restPosition(m, leg[0].back()) - restPosition(m, leg[0][1]);
            leftIndex = restAcross.dot(restUp.cross(restForward)) > 0 ? 0 : 1;
        }
    }
    for (int s = 0; s < 2; ++s) {
        const int side = (s == leftIndex) ? 0 : 1;
        const std::vector<int>& l = leg[s];
        const BodyRole legRoles[] = {BodyRole::HipL, BodyRole::KneeL, BodyRole::AnkleL, BodyRole::ToeL};
        for (std::size_t i = 0; i < 4 && i < l.size(); ++i)
            setIfFree(roles, roleAt(static_cast<int>(legRoles[i]) + side), l[i], RoleSource::Topology);
    }
    // Arms: match each arm to a side by which hip it is nearer to in the rest pose.
    for (int a = 0; a < 2; ++a) {
        const Eigen::Vector3d p = restPosition(m, armChain[a].back());
        const double toLeft = (p - restPosition(m, leg[leftIndex][0])).norm();
        const double toRight = (p - restPosition(m, leg[1 - leftIndex][0])).norm();
        const int side = toLeft < toRight ? 0 : 1;
        const std::vector<int> links = nonZeroLinks(m, armChain[a], 1);
        std::vector<int> arm;
        if (links.size() >= 3) arm.push_back(armChain[a][0]);
        arm.insert(arm.end(), links.begin(), links.end());
        const bool hasClavicle = links.size() >= 3;
        const BodyRole armRoles[] = {BodyRole::ClavicleL, BodyRole::ShoulderL, BodyRole::ElbowL, BodyRole::WristL};
        for (std::size_t i = 0; i < arm.size() && i + (hasClavicle ? 0 : 1) < 4; ++i)
            setIfFree(roles, roleAt(static_cast<int>(armRoles[i + (hasClavicle ? 0 : 1)]) + side), arm[i],
                      RoleSource::Topology);
    }
    setIfFree(roles, BodyRole::Pelvis, pelvis, RoleSource::Topology);
    setIfFree(roles, BodyRole::Chest, chest, RoleSource::Topology);
    const std::vector<int> neck = chainFrom(m, upper[2]);
    setIfFree(roles, BodyRole::Neck, neck.front(), RoleSource::Topology);
    if (neck.size() > 1) setIfFree(roles, BodyRole::Head, neck[1], RoleSource::Topology);
}

}  // namespace

const char* roleName(BodyRole role) { return kRoleNames[static_cast<int>(role)]; }

bool roleFromName(const std::string& name, BodyRole& role) {
    for (int r = 0; r < kBodyRoleCount; ++r)
        if (name == kRoleNames[r]) {
            role = roleAt(r);
            return true;
        }
    return false;
}

const char* roleSourceName(RoleSource source) {
    switch (source) {
        case RoleSource::Name:
            return "name";
        case RoleSource::Topology:
            return "topology";
        case RoleSource::User:
            return "user";
        case RoleSource::None:
            break;
    }
    return "none";
}

JointRoles findJointRoles(const Motion& motion) {
    JointRoles roles;
    matchByNames(motion, roles);
    const bool legsNamed = roles.has(BodyRole::HipL) || roles.has(BodyRole::KneeL) || roles.has(BodyRole::AnkleL);
    const bool armsNamed = roles.has(BodyRole::ShoulderL) || roles.has(BodyRole::ElbowL);
    if (!legsNamed && !armsNamed) {
        // Side-less names cannot be trusted to describe this skeleton: start over from its shape.
        roles = JointRoles();
        assignByShape(motion, roles);
    }
    completeByTopology(motion, roles);
    return roles;
}

void assignRole(JointRoles& roles, const Motion& motion, BodyRole role, const std::string& jointName) {
    const int r = static_cast<int>(role);
    if (jointName.empty()) {
        roles.joint[r] = -1;
        roles.source[r] = RoleSource::None;
        return;
    }
    const int joint = motion.findJoint(jointName);
    if (joint < 0)
        throw std::invalid_argument(std::string("cannot give role ") + roleName(role) + " to joint \"" + jointName +
                                    "\": the skeleton has no joint of that name");
    roles.joint[r] = joint;
    roles.source[r] = RoleSource::User;
}

const std::vector<BodyRole>& requiredGaitRoles() {
    static const std::vector<BodyRole> required = {BodyRole::Pelvis, BodyRole::HipL,   BodyRole::HipR,  BodyRole::KneeL,
                                                   BodyRole::KneeR,  BodyRole::AnkleL, BodyRole::AnkleR};
    return required;
}

std::vector<BodyRole> missingRoles(const JointRoles& roles, const std::vector<BodyRole>& required) {
    std::vector<BodyRole> out;
    for (BodyRole role : required)
        if (!roles.has(role)) out.push_back(role);
    return out;
}

std::string missingRolesMessage(const JointRoles& roles, const Motion& motion, const std::vector<BodyRole>& required) {
    const std::vector<BodyRole> missing = missingRoles(roles, required);
    if (missing.empty()) return "";
    std::string message = "no joint found for: ";
    for (std::size_t i = 0; i < missing.size(); ++i) message += (i ? ", " : "") + std::string(roleName(missing[i]));
    message += " (the skeleton's joints: ";
    for (std::size_t i = 0; i < motion.joints.size() && i < 40; ++i) message += (i ? ", " : "") + motion.joints[i].name;
    if (motion.joints.size() > 40) message += ", ...";
    message += "); assign them by name";
    return message;
}

}  // namespace anechoic
