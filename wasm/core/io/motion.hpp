// A parsed BVH motion: skeleton, channels and frames, plus forward kinematics.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace anechoic {

enum class ChannelType : std::uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

const char* channelName(ChannelType type);
inline bool isRotation(ChannelType type) { return type >= ChannelType::Xrotation; }
// 0, 1, 2 for X, Y, Z.
inline int channelAxis(ChannelType type) { return static_cast<int>(type) % 3; }

struct Joint {
    std::string name;
    int parent = -1;  // index into Motion::joints, -1 for a root
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    std::vector<ChannelType> channels;  // in file order; rotations compose in this order
    int firstChannel = 0;               // column of channels[0] in a frame row
};

struct EndSite {
    int parent = -1;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

struct Motion {
    std::vector<Joint> joints;  // parents always precede children
    std::vector<EndSite> endSites;
    double frameTime = 0.0;  // seconds
    int frameCount = 0;
    int channelCount = 0;
    std::vector<double> frames;  // frameCount x channelCount, row-major

    const double* frame(int index) const { return frames.data() + static_cast<std::size_t>(index) * channelCount; }
    double* frame(int index) { return frames.data() + static_cast<std::size_t>(index) * channelCount; }
    double fps() const { return frameTime > 0 ? 1.0 / frameTime : 0.0; }
    int findJoint(const std::string& name) const;
    // Bytes this motion holds: the object, its vectors' capacity and heap-allocated names.
    std::size_t memoryBytes() const;
};

// Global transforms of every joint for one frame. A joint's local transform is
// T(offset + position channels) * R(ch1) * R(ch2) * R(ch3), rotations in channel
// order (intrinsic), degrees in the file: the convention of three.js BVHLoader.
struct Pose {
    std::vector<Eigen::Vector3d> positions;
    std::vector<Eigen::Quaterniond> rotations;
};

Eigen::Quaterniond localRotation(const Joint& joint, const double* frameValues);
// OFFSET plus the position channels; with positionsReplaceOffsets a non-root joint's position
// channels replace the OFFSET components instead (the convention of exporters such as Bandai's).
Eigen::Vector3d localTranslation(const Joint& joint, const double* frameValues, bool positionsReplaceOffsets = false);
Pose forwardKinematics(const Motion& motion, int frameIndex);
// The same into caller-owned arrays of joints.size() entries each (no allocation per frame).
void forwardKinematics(const Motion& motion, int frameIndex, bool positionsReplaceOffsets, Eigen::Vector3d* positions,
                       Eigen::Quaterniond* rotations);
// Positions of all joints in all frames: frameCount x joints x 3, row-major.
std::vector<double> allJointPositions(const Motion& motion);
// Positions of all joints, then all end sites, in all frames: frameCount x (joints + end sites) x 3.
// End sites carry the tips (head top, toes, fingers) that a drawn body needs.
std::vector<double> allJointAndEndSitePositions(const Motion& motion);

}  // namespace anechoic
