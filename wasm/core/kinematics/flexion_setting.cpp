#include "flexion_setting.hpp"

#include "portable_math.hpp"

#include <cmath>

namespace anechoic {
namespace {
constexpr double kDegToRad = portable::kDegree;
using portable::wrap180;
}  // namespace

bool eulerChannels(const Joint& joint, EulerOrder& order, std::array<int, 3>& columns) {
    int n = 0;
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
        if (!isRotation(joint.channels[c])) continue;
        if (n == 3) return false;
        order[n] = channelAxis(joint.channels[c]);
        columns[n] = joint.firstChannel + static_cast<int>(c);
        ++n;
    }
    return n == 3 && order[0] != order[1] && order[1] != order[2] && order[0] != order[2];
}

bool isStrictAncestor(const std::vector<Joint>& joints, int ancestor, int joint) {
    for (int j = joints[joint].parent; j >= 0; j = joints[j].parent)
        if (j == ancestor) return true;
    return false;
}

void jointRotations(const std::vector<Joint>& joints, const double* channels, std::vector<Eigen::Quaterniond>& locals,
                    std::vector<Eigen::Quaterniond>& rotations) {
    locals.resize(joints.size());
    rotations.resize(joints.size());
    for (std::size_t j = 0; j < joints.size(); ++j) {
        locals[j] = localRotation(joints[j], channels);
        rotations[j] = joints[j].parent < 0 ? locals[j] : rotations[joints[j].parent] * locals[j];
    }
}

void setFlexion(const std::vector<Joint>& joints, AngleJoint joint, const AngleJointFrames& f, double target,
                double* channels, std::vector<Eigen::Quaterniond>& locals, std::vector<Eigen::Quaterniond>& rotations) {
    const int child = f.childJoint;
    const Eigen::Matrix3d parentAxes = rotations[f.parentJoint].toRotationMatrix() * f.parentLocal;
    const Eigen::Matrix3d childAxes = rotations[child].toRotationMatrix() * f.childLocal;
    const double base = anglesBetweenFrames(joint, parentAxes, childAxes, f.side)[0];
    const double delta = wrap180(target - base);
    const Eigen::Vector3d axis = flexionAxis(joint, parentAxes, f.side);
    const Eigen::Quaterniond turned = Eigen::Quaterniond(Eigen::AngleAxisd(delta * kDegToRad, axis)) * rotations[child];
    const int parent = joints[child].parent;
    locals[child] = parent < 0 ? turned : rotations[parent].conjugate() * turned;
    EulerOrder order;
    std::array<int, 3> columns;
    eulerChannels(joints[child], order, columns);
    const Eigen::Vector3d near(channels[columns[0]], channels[columns[1]], channels[columns[2]]);
    const Eigen::Vector3d angles = quaternionToEuler(locals[child], order, near);
    for (int i = 0; i < 3; ++i) channels[columns[i]] = angles[i];
    const int jointCount = static_cast<int>(joints.size());
    for (int j = child; j < jointCount; ++j)
        rotations[j] = joints[j].parent < 0 ? locals[j] : rotations[joints[j].parent] * locals[j];
}

}  // namespace anechoic
