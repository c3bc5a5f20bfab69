// The 21-joint human skeleton of the demo corpus: Mixamo-like names, Y up, facing +Z,
// the walker's left on +X, centimetres, rest pose a standing T-pose (legs and spine along
// the vertical, arms along +-X, feet forward), so every bone lies along its anatomical direction.
#pragma once

#include "motion.hpp"

namespace anechoic {

// Parents always precede children, so the enum is also the order of joints in the BVH.
enum DemoJoint : int {
    kHips,  // pelvis, the root: 6 channels
    kSpine,
    kChest,
    kNeck,
    kHead,
    kLeftShoulder,  // clavicle
    kLeftArm,       // shoulder joint, upper arm
    kLeftForeArm,   // elbow, forearm
    kLeftHand,      // wrist
    kRightShoulder,
    kRightArm,
    kRightForeArm,
    kRightHand,
    kLeftUpLeg,    // hip joint, thigh
    kLeftLeg,      // knee, shank
    kLeftFoot,     // ankle
    kLeftToeBase,  // ball of the foot (metatarsophalangeal joint)
    kRightUpLeg,
    kRightLeg,
    kRightFoot,
    kRightToeBase,
    kDemoJointCount
};

// Segment lengths in centimetres. proportionsForHeight gives the anthropometric means
// (Winter, "Biomechanics and Motor Control of Human Movement", segment lengths as
// fractions of body height); actors then vary each one a little.
struct BodyProportions {
    double height = 0;
    double hipDrop = 0;       // pelvis centre (root) to the line of the hip joints
    double hipHalfWidth = 0;  // root to each hip joint, sideways
    double thigh = 0;         // hip to knee
    double shank = 0;         // knee to ankle
    double ankleHeight = 0;   // ankle above the sole
    double ankleToBall = 0;   // ankle to ball of the foot, forward
    double ballToToeTip = 0;
    double heelBehindAnkle = 0;
    double lumbar = 0;  // root up to the Spine joint
    double thorax = 0;  // Spine up to the Chest joint
    double chestToNeck = 0;
    double neck = 0;           // neck base to the head joint
    double head = 0;           // head joint to the top of the head
    double clavicleRise = 0;   // chest joint up to the sternoclavicular joint
    double clavicleInset = 0;  // sideways from the midline to the sternoclavicular joint
    double clavicle = 0;       // sternoclavicular to shoulder joint
    double upperArm = 0;
    double forearm = 0;
    double hand = 0;

    double legLength() const { return thigh + shank + ankleHeight; }
    double standingRootHeight() const { return hipDrop + legLength(); }
};

BodyProportions proportionsForHeight(double heightCm);

// The skeleton with channels and End Sites, and no frames yet. The root has
// "Xposition Yposition Zposition Zrotation Xrotation Yrotation", every other joint
// "Zrotation Xrotation Yrotation". End Sites: head top, finger tips, toe tips.
Motion makeDemoSkeleton(const BodyProportions& body);

// The heel, in the frame of the foot segment (LeftFoot / RightFoot), relative to the ankle.
Eigen::Vector3d demoHeelOffset(const BodyProportions& body);

}  // namespace anechoic
