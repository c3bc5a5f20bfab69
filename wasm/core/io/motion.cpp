#include "motion.hpp"

#include "portable_math.hpp"

#include <stdexcept>

namespace anechoic {

const char* channelName(ChannelType type) {
    static const char* const names[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
    return names[static_cast<int>(type)];
}

int Motion::findJoint(const std::string& name) const {
    for (std::size_t i = 0; i < joints.size(); ++i)
        if (joints[i].name == name) return static_cast<int>(i);
    return -1;
}

namespace {
// Heap bytes of a string: none while it fits in the small-string buffer inside the object.
std::size_t heapBytes(const std::string& s) {
    const char* object = reinterpret_cast<const char*>(&s);
    const bool inline_ = s.data() >= object && s.data() < object + sizeof(std::string);
    return inline_ ? 0 : s.capacity() + 1;
}
}  // namespace

std::size_t Motion::memoryBytes() const {
    std::size_t bytes = sizeof(Motion) + joints.capacity() * sizeof(Joint) + endSites.capacity() * sizeof(EndSite) +
                        frames.capacity() * sizeof(double);
    for (const Joint& joint : joints) bytes += heapBytes(joint.name) + joint.channels.capacity() * sizeof(ChannelType);
    return bytes;
}

Eigen::Quaterniond localRotation(const Joint& joint, const double* frameValues) {
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
        const ChannelType type = joint.channels[c];
        if (!isRotation(type)) continue;
        const double angle = frameValues[joint.firstChannel + c] * portable::kDegree;
        rotation = rotation * Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(channelAxis(type))));
    }
    return rotation;
}

Eigen::Vector3d localTranslation(const Joint& joint, const double* frameValues, bool positionsReplaceOffsets) {
    const bool replace = positionsReplaceOffsets && joint.parent >= 0;
    Eigen::Vector3d translation = joint.offset;
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
        const ChannelType type = joint.channels[c];
        if (isRotation(type)) continue;
        const double value = frameValues[joint.firstChannel + c];
        translation[channelAxis(type)] = replace ? value : translation[channelAxis(type)] + value;
    }
    return translation;
}

void forwardKinematics(const Motion& motion, int frameIndex, bool positionsReplaceOffsets, Eigen::Vector3d* positions,
                       Eigen::Quaterniond* rotations) {
    if (frameIndex < 0 || frameIndex >= motion.frameCount)
        throw std::out_of_range("frame " + std::to_string(frameIndex) + " is outside 0.." +
                                std::to_string(motion.frameCount - 1));
    const double* values = motion.frame(frameIndex);
    for (std::size_t j = 0; j < motion.joints.size(); ++j) {
        const Joint& joint = motion.joints[j];
        const Eigen::Vector3d translation = localTranslation(joint, values, positionsReplaceOffsets);
        const Eigen::Quaterniond rotation = localRotation(joint, values);
        if (joint.parent < 0) {
            positions[j] = translation;
            rotations[j] = rotation;
        } else {
            positions[j] = positions[joint.parent] + rotations[joint.parent] * translation;
            rotations[j] = rotations[joint.parent] * rotation;
        }
    }
}

Pose forwardKinematics(const Motion& motion, int frameIndex) {
    Pose pose;
    pose.positions.resize(motion.joints.size());
    pose.rotations.resize(motion.joints.size());
    forwardKinematics(motion, frameIndex, false, pose.positions.data(), pose.rotations.data());
    return pose;
}

std::vector<double> allJointPositions(const Motion& motion) {
    std::vector<double> out;
    out.reserve(static_cast<std::size_t>(motion.frameCount) * motion.joints.size() * 3);
    for (int f = 0; f < motion.frameCount; ++f) {
        const Pose pose = forwardKinematics(motion, f);
        for (const Eigen::Vector3d& p : pose.positions) out.insert(out.end(), {p.x(), p.y(), p.z()});
    }
    return out;
}

std::vector<double> allJointAndEndSitePositions(const Motion& motion) {
    const std::size_t points = motion.joints.size() + motion.endSites.size();
    std::vector<double> out;
    out.reserve(static_cast<std::size_t>(motion.frameCount) * points * 3);
    for (int f = 0; f < motion.frameCount; ++f) {
        const Pose pose = forwardKinematics(motion, f);
        for (const Eigen::Vector3d& p : pose.positions) out.insert(out.end(), {p.x(), p.y(), p.z()});
        for (const EndSite& site : motion.endSites) {
            const Eigen::Vector3d p = pose.positions[site.parent] + pose.rotations[site.parent] * site.offset;
            out.insert(out.end(), {p.x(), p.y(), p.z()});
        }
    }
    return out;
}

}  // namespace anechoic
