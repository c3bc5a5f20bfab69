// A point-light stimulus computed frame by frame at exact times: the dots' 3-D positions in the
// walker's frame and their 2-D screen coordinates, with the manipulations of biological-motion
// research (inversion, mirroring, spatial and phase scrambling, limited-lifetime dots as Beintema &
// Lappe 2002, masking noise dots). The same code runs in the CLI and in the page's wasm module, and
// the numbers it writes are integers on fixed grids (positions 1e-4 file units, screen 1e-4 px), so
// both write the same CSV bytes: after the walker's joint positions are rounded to the grid, every
// step uses only +, -, *, /, sqrt and the portable trig of portable_math.hpp.
#pragma once

#include "stimulus_spec.hpp"
#include "synthesis.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace anechoic {

constexpr double kPositionGrid = 1e-4;  // file units per position step
constexpr double kScreenGrid = 1e-4;    // pixels per screen step

enum class DotKind { Walker, Lifetime, Noise };

struct StimulusDot {
    DotKind kind = DotKind::Walker;
    std::string label;  // walker: role or joint name; noise: "noise:" + the walker dot it moves like
    int source = -1;    // walker and noise: index of the walker dot (joint dot) it follows
    double phase = 0;   // cycles added to the gait phase (phase scrambling, noise phases)
};

// The mannequin (display mannequin): every joint of the skeleton below the carrier (no dummy root),
// in the dots' frame with the same travel, mirroring and inversion, at the same frame times.
struct StimulusBody {
    std::vector<std::string> jointNames;
    std::vector<int> parents;            // index into jointNames, -1 for the carrier
    std::vector<std::int64_t> position;  // kPositionGrid steps: frames x joints x 3
    std::vector<int> dotJoint;           // per walker dot: its joint's index in jointNames
};

// The camera that projects the dots, as 4x4 matrices (column-major, as OpenGL and three.js store
// them) on positions in file units (the CSV's x, y, z): clip = projection * view * (x, y, z, 1),
// screen px = ((ndc_x + 1) / 2 * width, (1 - ndc_y) / 2 * height). The view includes the facing
// turn; near and far enclose the walker (body or dots) over the whole stimulus.
struct StimulusView {
    double view[16], projection[16];
    double nearPlane = 0, farPlane = 0;
};

struct Stimulus {
    int frameCount = 0;
    double fps = 0;
    double cycleSeconds = 0;     // of the blended walk, at speed 1
    double durationSeconds = 0;  // frameCount / fps
    double walkerHeightPx = 0, dotSizePx = 0;
    std::vector<StimulusDot> dots;
    std::vector<std::string> segmentLabels;  // limb segments of the lifetime dots: "knee_l-ankle_l", ...
    // Walker frame (x = walker's left, y = up, z = forward), centred on the walker's bounding box
    // over the stimulus (before manipulations), in kPositionGrid steps: frames x dots x 3.
    std::vector<std::int64_t> position;
    std::vector<std::int64_t> screen;  // px from the image's top-left, kScreenGrid steps: frames x dots x 2
    // Lifetime dots, frames x dots (0 and -1 for the other dots): which life, which segment, where on it.
    std::vector<int> life, segment;
    std::vector<double> along;
    std::int64_t boxMin[3] = {0, 0, 0}, boxMax[3] = {0, 0, 0};  // the unmanipulated walker's dots
    StimulusBody body;                                          // display mannequin only (empty for dots)

    int dotCount() const { return static_cast<int>(dots.size()); }
    std::int64_t at(int frame, int dot, int axis) const {
        return position[(static_cast<std::size_t>(frame) * dots.size() + dot) * 3 + axis];
    }
};

// The joints a dot set puts dots on (labels: role names, or joint names for "all"); throws
// std::invalid_argument naming the roles the skeleton lacks.
std::vector<int> stimulusDotJoints(const SynthesisModel& model, const StimulusSpec& spec,
                                   std::vector<std::string>& labels);

// Throws std::invalid_argument for an invalid spec, an unknown style or roles the skeleton lacks.
Stimulus computeStimulus(const Synthesizer& synthesizer, const StimulusSpec& spec, const StimulusLimits& limits = {});

// The camera of computeStimulus's screen coordinates (same spec, same stimulus).
StimulusView stimulusView(const Stimulus& stimulus, const StimulusSpec& spec);

// One row per dot per frame: frame,time_s,dot,kind,label,life,x,y,z,screen_x,screen_y after a
// "#" line stating the id, frame count, fps and units.
std::string stimulusCsv(const Stimulus& stimulus, const std::string& id, const StimulusSpec& spec);
// The synthesised walk at the stimulus's frame times (no manipulations), as BVH.
std::string stimulusBvh(const Synthesizer& synthesizer, const StimulusSpec& spec, const Stimulus& stimulus);

}  // namespace anechoic
