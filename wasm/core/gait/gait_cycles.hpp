// Gait cycles of one walking trial: foot contacts, cycles between successive contacts of one
// foot (the right, or the left when the right lands fewer than twice), checks that a cycle is
// walking (the feet alternate; the body travels or the legs swing in turn as on a treadmill),
// outlier rejection, duration, cadence and speed, or why the trial is unusable.
#pragma once

#include "anatomy.hpp"
#include "joint_roles.hpp"
#include "motion.hpp"

#include <string>
#include <vector>

namespace anechoic {

struct GaitOptions {
    // Metres per file unit; 0 = infer from body size (a leg, hip to ankle, of 0.84 m, snapped
    // to m, dm, cm, mm or inch when within 20% of one of them).
    double unitScale = 0;
    // A cycle is rejected when its duration is further than this fraction from the median.
    double maxDurationDeviation = 0.25;
    // Plausible cycle durations, seconds.
    double minCycleSeconds = 0.4;
    double maxCycleSeconds = 4.0;
    // Walking: the other foot lands within this fraction of half the cycle (0.5 +- 0.15; the
    // kept cycles of the demo, Bandai and CMU walks reach 0.10, a stylised zombie walk 0.13) ...
    double maxContactPhaseDeviation = 0.15;
    // ... and the pelvis travels at least this fast (m/s), or else both hips swing through at
    // least minHipSwingDegrees of flexion in turn (treadmill-like).
    double minTravelSpeed = 0.15;
    double minHipSwingDegrees = 10.0;
    // A clip with fewer than two right-foot contacts that loops (its last frame repeats the
    // first, or runs on into it like any other frame step) is one cycle when this is on.
    // Off by default: such a clip holds no two contacts, so by the definition above it has
    // no full cycle, and the reason then says that it looks like a loop.
    bool useLoopingClips = false;
};

enum class CycleMethod { FootContacts, HipFlexionPeriod, LoopingClip, None };
const char* cycleMethodName(CycleMethod method);
enum class Foot { Right, Left };
const char* footName(Foot foot);  // "right", "left"

struct GaitCycle {
    int startFrame = 0;             // a contact of startFoot (right, unless the right lands fewer than twice)
    int endFrame = 0;               // the next one (the cycle is frames start..end, end = next cycle's start);
                                    // in a looping clip frames run past the end: frame i means i % loopPeriod
    double duration = 0;            // seconds
    double speed = 0;               // m/s, horizontal pelvis travel over the cycle
    Foot startFoot = Foot::Right;   // the foot whose contacts delimit the cycle
    double otherContactPhase = -1;  // the other foot's contact (nearest half) as a fraction of the cycle, -1 when none
    // Where a right-foot-delimited cycle would start, as a fraction of this one: 0 for right-foot
    // cycles, otherContactPhase for left-foot ones. Time-normalised cycles are rotated by it so
    // that phase 0 is always a right-foot contact.
    double alignPhase = 0;
    bool kept = true;
    std::string rejection;  // why it was dropped, when !kept
};

struct GaitAnalysis {
    CycleMethod method = CycleMethod::None;
    std::vector<int> rightContacts, leftContacts;  // contact onsets (frames)
    Foot cycleFoot = Foot::Right;                  // whose contacts delimit the cycles
    std::vector<GaitCycle> cycles;                 // every candidate, kept or not
    int keptCycles = 0;
    double cycleDuration = 0;  // median of kept cycles, seconds
    double cadence = 0;        // steps per minute (two steps per cycle)
    double speed = 0;          // m/s, mean of kept cycles
    double unitScale = 0;      // metres per file unit used
    bool unitScaleInferred = true;
    int loopPeriod = 0;  // frames of a looping clip used as one cycle, 0 otherwise
    bool usable = false;
    std::string reason;              // why unusable
    std::vector<std::string> notes;  // special handling, in words

    std::vector<int> keptCycleIndices() const;
};

double inferUnitScale(double legLengthUnits);

GaitAnalysis analyseGait(const SkeletonTrack& track, const JointRoles& roles, const JointAngles& angles,
                         const GaitOptions& options = {});

}  // namespace anechoic
