// Gait cycles of one walking trial: foot contacts, cycles between successive right-foot
// contacts, outlier rejection, duration, cadence and speed, or why the trial is unusable.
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
    // A clip with fewer than two right-foot contacts that loops (its last frame repeats the
    // first, or runs on into it like any other frame step) is one cycle when this is on.
    // Off by default: such a clip holds no two contacts, so by the definition above it has
    // no full cycle, and the reason then says that it looks like a loop.
    bool useLoopingClips = false;
};

enum class CycleMethod { FootContacts, HipFlexionPeriod, LoopingClip, None };
const char* cycleMethodName(CycleMethod method);

struct GaitCycle {
    int startFrame = 0;            // a right-foot contact
    int endFrame = 0;              // the next one (the cycle is frames start..end, end = next cycle's start);
                                   // in a looping clip frames run past the end: frame i means i % loopPeriod
    double duration = 0;           // seconds
    double speed = 0;              // m/s, horizontal pelvis travel over the cycle
    double leftContactPhase = -1;  // left-foot contact as a fraction of the cycle, -1 when none
    bool kept = true;
    std::string rejection;  // why it was dropped, when !kept
};

struct GaitAnalysis {
    CycleMethod method = CycleMethod::None;
    std::vector<int> rightContacts, leftContacts;  // contact onsets (frames)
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
