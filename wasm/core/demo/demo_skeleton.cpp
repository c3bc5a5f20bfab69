#include "demo_skeleton.hpp"

#include <stdexcept>
#include <string>

namespace anechoic {
namespace {

const char* const kNames[kDemoJointCount] = {
    "Hips",        "Spine",    "Chest",         "Neck",       "Head",         "LeftShoulder", "LeftArm",
    "LeftForeArm", "LeftHand", "RightShoulder", "RightArm",   "RightForeArm", "RightHand",    "LeftUpLeg",
    "LeftLeg",     "LeftFoot", "LeftToeBase",   "RightUpLeg", "RightLeg",     "RightFoot",    "RightToeBase"};

const int kParents[kDemoJointCount] = {
    -1,         kHips,        kSpine,    kChest,         kNeck,       kChest,        kLeftShoulder,
    kLeftArm,   kLeftForeArm, kChest,    kRightShoulder, kRightArm,   kRightForeArm, kHips,
    kLeftUpLeg, kLeftLeg,     kLeftFoot, kHips,          kRightUpLeg, kRightLeg,     kRightFoot};

}  // namespace

BodyProportions proportionsForHeight(double h) {
    BodyProportions b;
    b.height = h;
    b.hipDrop = 0.020 * h;
    b.hipHalfWidth = 0.050 * h;
    b.thigh = 0.245 * h;  // hip joint at 0.530 h, knee at 0.285 h
    b.shank = 0.246 * h;  // ankle at 0.039 h
    b.ankleHeight = 0.039 * h;
    b.ankleToBall = 0.0745 * h;  // foot length 0.152 h: heel 24 %, ankle, ball at 73 %, tip
    b.ballToToeTip = 0.041 * h;
    b.heelBehindAnkle = 0.0365 * h;
    b.lumbar = 0.060 * h;
    b.thorax = 0.110 * h;
    b.chestToNeck = 0.110 * h;  // neck base (C7) at about 0.83 h
    b.neck = 0.050 * h;
    b.head = 0.120 * h;  // top of the head at 1.0 h
    b.clavicleRise = 0.085 * h;
    b.clavicleInset = 0.015 * h;
    b.clavicle = 0.115 * h;  // shoulder joints 0.26 h apart (Winter's shoulder width)
    b.upperArm = 0.186 * h;
    b.forearm = 0.146 * h;
    b.hand = 0.108 * h;
    return b;
}

Eigen::Vector3d demoHeelOffset(const BodyProportions& b) { return {0, -b.ankleHeight, -b.heelBehindAnkle}; }

Motion makeDemoSkeleton(const BodyProportions& b) {
    const Eigen::Vector3d offsets[kDemoJointCount] = {
        {0, 0, 0},
        {0, b.lumbar, 0},
        {0, b.thorax, 0},
        {0, b.chestToNeck, 0},
        {0, b.neck, 0},
        {b.clavicleInset, b.clavicleRise, 0},
        {b.clavicle, 0, 0},
        {b.upperArm, 0, 0},
        {b.forearm, 0, 0},
        {-b.clavicleInset, b.clavicleRise, 0},
        {-b.clavicle, 0, 0},
        {-b.upperArm, 0, 0},
        {-b.forearm, 0, 0},
        {b.hipHalfWidth, -b.hipDrop, 0},
        {0, -b.thigh, 0},
        {0, -b.shank, 0},
        {0, -b.ankleHeight, b.ankleToBall},
        {-b.hipHalfWidth, -b.hipDrop, 0},
        {0, -b.thigh, 0},
        {0, -b.shank, 0},
        {0, -b.ankleHeight, b.ankleToBall},
    };
    Motion motion;
    for (int j = 0; j < kDemoJointCount; ++j) {
        Joint joint;
        joint.name = kNames[j];
        joint.parent = kParents[j];
        joint.offset = offsets[j];
        joint.firstChannel = motion.channelCount;
        if (j == kHips)
            joint.channels = {ChannelType::Xposition, ChannelType::Yposition, ChannelType::Zposition,
                              ChannelType::Zrotation, ChannelType::Xrotation, ChannelType::Yrotation};
        else
            joint.channels = {ChannelType::Zrotation, ChannelType::Xrotation, ChannelType::Yrotation};
        motion.channelCount += static_cast<int>(joint.channels.size());
        motion.joints.push_back(std::move(joint));
    }
    motion.endSites = {{kHead, {0, b.head, 0}},
                       {kLeftHand, {b.hand, 0, 0}},
                       {kRightHand, {-b.hand, 0, 0}},
                       {kLeftToeBase, {0, 0, b.ballToToeTip}},
                       {kRightToeBase, {0, 0, b.ballToToeTip}}};
    return motion;
}

}  // namespace anechoic
