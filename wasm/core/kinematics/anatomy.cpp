#include "anatomy.hpp"

#include "diagnostics.hpp"
#include "portable_math.hpp"

#include <cmath>
#include <limits>

namespace anechoic {
namespace {

using portable::kPi;
constexpr double kRadToDeg = 180.0 / kPi;

const char* const kAngleJointNames[kAngleJointCount] = {"hip_l",      "hip_r",      "knee_l",     "knee_r",  "ankle_l",
                                                        "ankle_r",    "shoulder_l", "shoulder_r", "elbow_l", "elbow_r",
                                                        "clavicle_l", "clavicle_r", "spine"};
const char* const kComponentNames[kAngleComponentCount] = {"flexion", "abduction", "rotation"};

using Vec = Eigen::Vector3d;
using Mat = Eigen::Matrix3d;

bool positionChannelsEqualOffsets(const Motion& motion) {
    if (motion.frameCount == 0) return false;
    int withPositions = 0, equal = 0;
    const double* values = motion.frame(0);
    for (const Joint& joint : motion.joints) {
        if (joint.parent < 0) continue;
        bool any = false, same = true;
        for (std::size_t c = 0; c < joint.channels.size(); ++c) {
            if (isRotation(joint.channels[c])) continue;
            any = true;
            const double offset = joint.offset[channelAxis(joint.channels[c])];
            if (std::abs(values[joint.firstChannel + c] - offset) > 1e-4 * std::max(1.0, joint.offset.norm()))
                same = false;
        }
        if (!any) continue;
        ++withPositions;
        if (same) ++equal;
    }
    return withPositions > 0 && equal >= 0.8 * withPositions;
}

// An anatomical frame (columns u, f, l) fixed in the local frame of `joint`.
struct SegmentFrame {
    int joint = -1;
    Mat local = Mat::Identity();
    bool valid() const { return joint >= 0; }
};

Mat globalAxes(const SkeletonTrack& t, int frame, const SegmentFrame& s) {
    return t.rotation(frame, s.joint).toRotationMatrix() * s.local;
}

// Sum over frames of a global vector expressed in the local frame of `joint`.
template <typename F>
Vec sumLocal(const SkeletonTrack& t, int joint, F&& globalVector) {
    Vec sum = Vec::Zero();
    for (int f = 0; f < t.frameCount; ++f) sum += t.rotation(f, joint).conjugate() * globalVector(f);
    return sum;
}

Vec orthogonalTo(const Vec& v, const Vec& unitAxis) { return v - v.dot(unitAxis) * unitAxis; }

// Frame with a given left axis and an up hint (pelvis, chest, clavicle).
Mat frameFromLeftAndUp(const Vec& left, const Vec& upHint) {
    const Vec l = left.normalized();
    const Vec u = orthogonalTo(upHint, l).normalized();
    Mat m;
    m.col(0) = u;
    m.col(1) = l.cross(u);
    m.col(2) = l;
    return m;
}

struct Context {
    const Motion& motion;
    const SkeletonTrack& track;
    const JointRoles& roles;
    Vec up;
};

Vec position(const Context& c, int frame, BodyRole role) { return c.track.position(frame, c.roles[role]); }

// Trunk segments. Left: the line between a pair of joints, from the motion. Up: the direction
// to the first joint on the way to `towards` that is away from the segment's joint (rigid when
// it is a child, so exact), or without one the segment's mean posture relative to `up`.
SegmentFrame trunkFrame(const Context& c, BodyRole segment, BodyRole leftJoint, BodyRole rightJoint, BodyRole towards,
                        double minDistance) {
    SegmentFrame frame;
    if (!c.roles.has(segment) || !c.roles.has(leftJoint) || !c.roles.has(rightJoint)) return frame;
    frame.joint = c.roles[segment];
    const Vec left = sumLocal(c.track, frame.joint,
                              [&](int f) { return Vec(position(c, f, leftJoint) - position(c, f, rightJoint)); });
    if (left.norm() < 1e-12) return SegmentFrame();
    const Vec l = left.normalized();
    Vec upHint = Vec::Zero();
    if (c.roles.has(towards) && c.roles[towards] != frame.joint) {
        std::vector<int> path;  // from `towards` down to just above the segment's joint
        for (int j = c.roles[towards]; j >= 0 && j != frame.joint; j = c.motion.joints[j].parent) path.push_back(j);
        for (auto it = path.rbegin(); it != path.rend() && upHint.norm() == 0; ++it) {
            const Vec line =
                sumLocal(c.track, frame.joint,
                         [&](int f) { return Vec(c.track.position(f, *it) - c.track.position(f, frame.joint)); }) /
                c.track.frameCount;
            if (orthogonalTo(line, l).norm() > minDistance) upHint = line;
        }
    }
    if (upHint.norm() == 0) upHint = sumLocal(c.track, frame.joint, [&](int) { return c.up; });
    frame.local = frameFromLeftAndUp(l, upHint);
    return frame;
}

double meanDistance(const Context& c, BodyRole a, BodyRole b) {
    if (!c.roles.has(a) || !c.roles.has(b)) return 0;
    double sum = 0;
    for (int f = 0; f < c.track.frameCount; ++f) sum += (position(c, f, a) - position(c, f, b)).norm();
    return sum / c.track.frameCount;
}

// A limb segment from `proximal` to `distal`, carried by the distal joint's parent. Its left
// axis is the hinge between `hingeFrom -> hingeAt` and `hingeAt -> hingeTo`, signed to point
// to the body's left (`bodyLeft`); `alongForward` makes the long axis the forward axis (foot).
struct HingeJoints {
    int from, at, to;
};
SegmentFrame limbFrame(const Context& c, int proximal, int distal, const HingeJoints& hinge, const SegmentFrame& body,
                       bool alongForward) {
    SegmentFrame frame;
    if (proximal < 0 || distal < 0 || !body.valid()) return frame;
    frame.joint = c.motion.joints[distal].parent;
    const SkeletonTrack& t = c.track;
    const Vec longAxis = sumLocal(
        t, frame.joint, [&](int f) { return Vec((t.position(f, distal) - t.position(f, proximal)).normalized()); });
    if (longAxis.norm() < 1e-9) return SegmentFrame();
    const Vec p = longAxis.normalized();
    Vec hingeAxis = Vec::Zero();
    double weight = 0;
    if (hinge.from >= 0 && hinge.at >= 0 && hinge.to >= 0) {
        hingeAxis = sumLocal(t, frame.joint, [&](int f) {
            const Vec a = t.position(f, hinge.at) - t.position(f, hinge.from);
            const Vec b = t.position(f, hinge.to) - t.position(f, hinge.at);
            weight += a.norm() * b.norm();
            return Vec(a.cross(b));
        });
    }
    const auto bodyLeft = [&](int f) { return Vec(globalAxes(t, f, body).col(2)); };
    // A limb that never bends has no hinge to see: take the body's left instead.
    if (weight == 0 || orthogonalTo(hingeAxis, p).norm() < 0.02 * weight)
        hingeAxis = sumLocal(t, frame.joint, bodyLeft);
    double sign = 0;
    for (int f = 0; f < t.frameCount; ++f) sign += (t.rotation(f, frame.joint) * hingeAxis).dot(bodyLeft(f));
    if (sign < 0) hingeAxis = -hingeAxis;
    const Vec l = orthogonalTo(hingeAxis, p).normalized();
    if (!std::isfinite(l.x())) return SegmentFrame();
    if (alongForward) {
        frame.local.col(1) = p;
        frame.local.col(2) = l;
        frame.local.col(0) = p.cross(l);
    } else {
        frame.local.col(0) = -p;
        frame.local.col(2) = l;
        frame.local.col(1) = l.cross(-p);
    }
    return frame;
}

SegmentFrame clavicleFrame(const Context& c, BodyRole clavicle, BodyRole shoulder, const SegmentFrame& chest,
                           double side) {
    SegmentFrame frame;
    if (!c.roles.has(clavicle) || !c.roles.has(shoulder) || !chest.valid()) return frame;
    frame.joint = c.motion.joints[c.roles[shoulder]].parent;
    const SkeletonTrack& t = c.track;
    const Vec out =
        sumLocal(t, frame.joint, [&](int f) { return Vec(position(c, f, shoulder) - position(c, f, clavicle)); });
    if (out.norm() < 1e-9) return SegmentFrame();
    const Vec up = sumLocal(t, frame.joint, [&](int f) { return Vec(globalAxes(t, f, chest).col(0)); });
    frame.local = frameFromLeftAndUp(side * out, up);
    return frame;
}

// A joint's neutral child direction, its flexion and abduction axes and the child axis whose
// twist is the rotation, in the parent's (u, f, l) coordinates, for the LEFT side; the right
// side is the mirror image through the sagittal plane.
struct JointSpec {
    Vec neutral, flexionAxis, abductionAxis, twistReference;
};
JointSpec specFor(AngleJoint joint) {
    const Vec u(1, 0, 0), f(0, 1, 0), l(0, 0, 1);
    switch (joint) {
        case AngleJoint::KneeL:
        case AngleJoint::KneeR:
            return {-u, l, f, f};
        case AngleJoint::AnkleL:
        case AngleJoint::AnkleR:
            return {f, -l, u, u};
        case AngleJoint::ClavicleL:
        case AngleJoint::ClavicleR:
            return {l, -u, f, u};
        case AngleJoint::Spine:
            return {u, l, -f, f};
        default:
            return {-u, -l, f, f};  // hip, shoulder, elbow
    }
}

// One frame's angles (degrees, flexion not yet unwrapped) from the two segment frames.
Eigen::Vector3d decompose(const Mat& parent, const Mat& child, const JointSpec& spec, double side) {
    // Mirror for the right side: polar vectors flip their l component, axial vectors their u, f.
    const Eigen::Vector3d polar(1, 1, side), axial(side, side, 1);
    const Vec n0 = parent * spec.neutral.cwiseProduct(polar);
    const Vec flexAxis = parent * spec.flexionAxis.cwiseProduct(axial);
    const Vec abdAxis = parent * spec.abductionAxis.cwiseProduct(axial);
    const Vec e0 = parent * spec.twistReference.cwiseProduct(polar);
    const Vec d = child * spec.neutral.cwiseProduct(polar);
    const Vec ec = child * spec.twistReference.cwiseProduct(polar);
    const double flexion = std::atan2(d.dot(flexAxis.cross(n0)), d.dot(n0));
    const double abduction = std::asin(std::max(-1.0, std::min(1.0, d.dot(abdAxis.cross(n0)))));
    const Eigen::Quaterniond carried =
        Eigen::Quaterniond(Eigen::AngleAxisd(flexion, flexAxis)) * Eigen::AngleAxisd(abduction, abdAxis);
    const Vec reference = carried * e0;
    const double rotation = side * std::atan2(reference.cross(ec).dot(d), reference.dot(ec));
    return Eigen::Vector3d(flexion, abduction, rotation) * kRadToDeg;
}

void unwrapColumn(Eigen::MatrixXd& m, int column) {
    for (Eigen::Index r = 1; r < m.rows(); ++r) {
        double& v = m(r, column);
        const double previous = m(r - 1, column);
        v -= 360.0 * std::round((v - previous) / 360.0);
    }
}

Vec snapToFileAxis(const Vec& v, bool& snapped) {
    snapped = false;
    for (int axis = 0; axis < 3; ++axis) {
        if (std::abs(v[axis]) > std::cos(15.0 / kRadToDeg)) {
            snapped = true;
            return Vec::Unit(axis) * (v[axis] > 0 ? 1.0 : -1.0);
        }
    }
    return v;
}

}  // namespace

SkeletonTrack sampleSkeleton(const Motion& motion, PositionChannels mode) {
    SkeletonTrack t;
    t.frameCount = motion.frameCount;
    t.jointCount = static_cast<int>(motion.joints.size());
    t.frameTime = motion.frameTime;
    t.positionsReplaceOffsets = mode == PositionChannels::ReplaceOffset ||
                                (mode == PositionChannels::Auto && positionChannelsEqualOffsets(motion));
    t.positions.resize(static_cast<std::size_t>(t.frameCount) * t.jointCount);
    t.rotations.resize(t.positions.size());
    for (int f = 0; f < t.frameCount; ++f) {
        const std::size_t first = static_cast<std::size_t>(f) * t.jointCount;
        forwardKinematics(motion, f, t.positionsReplaceOffsets, t.positions.data() + first, t.rotations.data() + first);
    }
    return t;
}

std::vector<double> jointAndEndSitePositions(const SkeletonTrack& track, const Motion& motion) {
    std::vector<double> out;
    out.reserve(static_cast<std::size_t>(track.frameCount) * (track.jointCount + motion.endSites.size()) * 3);
    for (int f = 0; f < track.frameCount; ++f) {
        for (int j = 0; j < track.jointCount; ++j) {
            const Vec& p = track.position(f, j);
            out.insert(out.end(), {p.x(), p.y(), p.z()});
        }
        for (const EndSite& site : motion.endSites) {
            const Vec p = track.position(f, site.parent) + track.rotation(f, site.parent) * site.offset;
            out.insert(out.end(), {p.x(), p.y(), p.z()});
        }
    }
    return out;
}

const char* angleJointName(AngleJoint joint) { return kAngleJointNames[static_cast<int>(joint)]; }
const char* angleComponentName(AngleComponent component) { return kComponentNames[static_cast<int>(component)]; }
bool angleJointFromName(const std::string& name, AngleJoint& joint) {
    for (int j = 0; j < kAngleJointCount; ++j)
        if (name == kAngleJointNames[j]) {
            joint = static_cast<AngleJoint>(j);
            return true;
        }
    return false;
}
bool angleComponentFromName(const std::string& name, AngleComponent& component) {
    for (int c = 0; c < kAngleComponentCount; ++c)
        if (name == kComponentNames[c]) {
            component = static_cast<AngleComponent>(c);
            return true;
        }
    return false;
}

AnatomicalFrames anatomicalFrames(const Motion& motion, const SkeletonTrack& track, const JointRoles& roles,
                                  const std::string& fileName) {
    const std::string missing = missingRolesMessage(roles, motion, requiredGaitRoles());
    if (!missing.empty())
        throw InputError({Severity::Error, fileName, 0, 0, "cannot compute joint angles: " + missing});
    if (track.frameCount < 1)
        throw InputError({Severity::Error, fileName, 0, 0, "cannot compute joint angles: no frames"});

    AnatomicalFrames out;
    BodyAxes& body = out.body;

    // Up: legs swing about the vertical, so pelvis-above-ankles is vertical on average.
    Vec upSum = Vec::Zero();
    double legSum = 0;
    for (int f = 0; f < track.frameCount; ++f) {
        const auto p = [&](BodyRole r) { return track.position(f, roles[r]); };
        upSum += p(BodyRole::Pelvis) - 0.5 * (p(BodyRole::AnkleL) + p(BodyRole::AnkleR));
        legSum += (p(BodyRole::KneeL) - p(BodyRole::HipL)).norm() + (p(BodyRole::AnkleL) - p(BodyRole::KneeL)).norm() +
                  (p(BodyRole::KneeR) - p(BodyRole::HipR)).norm() + (p(BodyRole::AnkleR) - p(BodyRole::KneeR)).norm();
    }
    body.legLength = legSum / (2.0 * track.frameCount);
    if (upSum.norm() < 1e-12)
        throw InputError(
            {Severity::Error, fileName, 0, 0, "cannot find the body's up direction: the ankles are at the pelvis"});
    body.up = snapToFileAxis(upSum.normalized(), body.upSnapped);

    const Context c{motion, track, roles, body.up};
    // The pelvis' up is its mean posture (rigs place the first spine joint anywhere around the
    // hips); the chest's is the line to the neck. The chest's left is the clavicle line when
    // the clavicles are apart (they are rigid there), else the shoulder line.
    const SegmentFrame pelvis = trunkFrame(c, BodyRole::Pelvis, BodyRole::HipL, BodyRole::HipR, BodyRole::Pelvis, 0);
    if (!pelvis.valid())
        throw InputError({Severity::Error, fileName, 0, 0, "cannot find the pelvis axes: the hip joints coincide"});
    const bool claviclesApart = meanDistance(c, BodyRole::ClavicleL, BodyRole::ClavicleR) >
                                0.3 * meanDistance(c, BodyRole::ShoulderL, BodyRole::ShoulderR);
    const SegmentFrame chest =
        trunkFrame(c, BodyRole::Chest, claviclesApart ? BodyRole::ClavicleL : BodyRole::ShoulderL,
                   claviclesApart ? BodyRole::ClavicleR : BodyRole::ShoulderR,
                   c.roles.has(BodyRole::Head) ? BodyRole::Head : BodyRole::Neck, 0.05 * body.legLength);

    // Forward = walking direction; facing is checked against it.
    const Vec travel = position(c, track.frameCount - 1, BodyRole::Pelvis) - position(c, 0, BodyRole::Pelvis);
    const Vec horizontalTravel = orthogonalTo(travel, body.up);
    body.travel = horizontalTravel.norm();
    Vec facing = Vec::Zero();
    for (int f = 0; f < track.frameCount; ++f) facing += globalAxes(track, f, pelvis).col(1);
    facing = orthogonalTo(facing, body.up);
    if (body.travel > 0.3 * body.legLength) {
        body.forward = horizontalTravel.normalized();
        body.facesTravel = facing.dot(body.forward) >= 0;
    } else if (facing.norm() > 1e-12) {
        body.forward = facing.normalized();
    } else {
        body.forward = orthogonalTo(Vec::UnitZ(), body.up).norm() > 0.5
                           ? orthogonalTo(Vec::UnitZ(), body.up).normalized()
                           : orthogonalTo(Vec::UnitX(), body.up).normalized();
    }
    body.left = body.up.cross(body.forward);

    const auto store = [&](AngleJoint joint, const SegmentFrame& parent, const SegmentFrame& child, double side) {
        if (!parent.valid() || !child.valid()) return;
        AngleJointFrames& frames = out.joints[static_cast<int>(joint)];
        frames.available = true;
        frames.parentJoint = parent.joint;
        frames.childJoint = child.joint;
        frames.parentLocal = parent.local;
        frames.childLocal = child.local;
        frames.side = side;
    };
    auto joint = [&](BodyRole r) { return roles[r]; };
    // Segment frames per side; a missing role leaves its frames (and angles) out.
    for (int side = 0; side < 2; ++side) {
        const double s = side == 0 ? 1.0 : -1.0;
        const auto r = [&](BodyRole left) { return roleAt(static_cast<int>(left) + side); };
        const auto a = [&](AngleJoint left) { return static_cast<AngleJoint>(static_cast<int>(left) + side); };
        const int hip = joint(r(BodyRole::HipL)), knee = joint(r(BodyRole::KneeL)), ankle = joint(r(BodyRole::AnkleL));
        const int toe = joint(r(BodyRole::ToeL));
        const int shoulder = joint(r(BodyRole::ShoulderL)), elbow = joint(r(BodyRole::ElbowL)),
                  wrist = joint(r(BodyRole::WristL));
        const SegmentFrame thigh = limbFrame(c, hip, knee, {hip, knee, ankle}, pelvis, false);
        const SegmentFrame shank = limbFrame(
            c, knee, ankle, toe >= 0 ? HingeJoints{knee, ankle, toe} : HingeJoints{hip, knee, ankle}, pelvis, false);
        const SegmentFrame foot = limbFrame(c, ankle, toe, {knee, ankle, toe}, pelvis, true);
        const SegmentFrame upperArm = limbFrame(c, shoulder, elbow, {shoulder, elbow, wrist}, chest, false);
        const SegmentFrame forearm = limbFrame(c, elbow, wrist, {shoulder, elbow, wrist}, chest, false);
        const SegmentFrame clavicle = clavicleFrame(c, r(BodyRole::ClavicleL), r(BodyRole::ShoulderL), chest, s);
        store(a(AngleJoint::HipL), pelvis, thigh, s);
        store(a(AngleJoint::KneeL), thigh, shank, s);
        store(a(AngleJoint::AnkleL), shank, foot, s);
        store(a(AngleJoint::ShoulderL), chest, upperArm, s);
        store(a(AngleJoint::ElbowL), upperArm, forearm, s);
        store(a(AngleJoint::ClavicleL), chest, clavicle, s);
    }
    store(AngleJoint::Spine, pelvis, chest, 1.0);
    return out;
}

Eigen::Vector3d anglesBetweenFrames(AngleJoint joint, const Eigen::Matrix3d& parentGlobal,
                                    const Eigen::Matrix3d& childGlobal, double side) {
    return decompose(parentGlobal, childGlobal, specFor(joint), side);
}

Eigen::Vector3d flexionAxis(AngleJoint joint, const Eigen::Matrix3d& parentGlobal, double side) {
    const Eigen::Vector3d axial(side, side, 1);
    return parentGlobal * specFor(joint).flexionAxis.cwiseProduct(axial);
}

JointAngles computeJointAngles(const Motion& motion, const SkeletonTrack& track, const JointRoles& roles,
                               const std::string& fileName) {
    const AnatomicalFrames frames = anatomicalFrames(motion, track, roles, fileName);
    JointAngles out;
    out.frameCount = track.frameCount;
    out.frameTime = track.frameTime;
    out.positionsReplaceOffsets = track.positionsReplaceOffsets;
    out.body = frames.body;
    out.degrees = Eigen::MatrixXd::Constant(track.frameCount, kAngleJointCount * kAngleComponentCount,
                                            std::numeric_limits<double>::quiet_NaN());
    for (int j = 0; j < kAngleJointCount; ++j) {
        const AngleJointFrames& pair = frames.joints[j];
        if (!pair.available) continue;
        const AngleJoint angleJoint = static_cast<AngleJoint>(j);
        for (int f = 0; f < track.frameCount; ++f) {
            const Mat parent = track.rotation(f, pair.parentJoint).toRotationMatrix() * pair.parentLocal;
            const Mat child = track.rotation(f, pair.childJoint).toRotationMatrix() * pair.childLocal;
            out.degrees.block<1, 3>(f, angleColumn(angleJoint, AngleComponent::Flexion)) =
                anglesBetweenFrames(angleJoint, parent, child, pair.side).transpose();
        }
        out.available[j] = true;
        unwrapColumn(out.degrees, j * kAngleComponentCount + static_cast<int>(AngleComponent::Flexion));
        unwrapColumn(out.degrees, j * kAngleComponentCount + static_cast<int>(AngleComponent::Rotation));
    }
    return out;
}

}  // namespace anechoic
