// The parameters of one psychophysics stimulus, and a design (factors x levels) that expands to a
// set of them. Every field, its unit and its JSON name: docs/stimuli.md.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace anechoic {

enum class DotSet { Johansson13, Troje15, AllJoints, Custom };
enum class Projection { Orthographic, Perspective };
enum class SizeUnit { Pixels, Degrees };  // degrees of visual angle (viewingDistanceCm, pixelsPerCm)
enum class DurationUnit { Cycles, Seconds };
// Dots, or the mannequin (the body drawn by the dots' camera at the dots' frame times; dot-only
// manipulations are refused with it).
enum class StimulusDisplay { Dots, Mannequin };

struct StimulusSpec {
    std::map<std::string, double> style;  // style name -> slider value; unlisted styles 0
    DotSet dotSet = DotSet::Troje15;
    std::vector<std::string> customDots;  // role names (joint_roles.hpp) when dotSet is Custom
    // Camera: azimuth 0 = in front of the walker, 90 = at its left side; elevation > 0 = above.
    double azimuthDeg = 90, elevationDeg = 0, facingDeg = 0;
    Projection projection = Projection::Orthographic;
    double fieldOfViewDeg = 30;  // vertical, perspective only
    double walkerHeight = 400;   // the vertical extent of the walker's dots on screen
    SizeUnit walkerHeightUnit = SizeUnit::Pixels;
    double dotSize = 8;  // diameter
    SizeUnit dotSizeUnit = SizeUnit::Pixels;
    std::string dotColour = "#ffffff", backgroundColour = "#000000";
    bool translating = false;  // false: in place (treadmill)
    double startPhase = 0;     // gait cycles, [0, 1): 0 = right-foot contact
    double duration = 2;
    DurationUnit durationUnit = DurationUnit::Cycles;
    double speed = 1;  // playback speed (2 = a cycle takes half its modelled duration)
    double fps = 60;
    int width = 1280, height = 720;  // image, px
    double viewingDistanceCm = 57, pixelsPerCm = 37.8;
    bool inverted = false, mirrored = false, spatialScramble = false, phaseScramble = false;
    int lifetimeDots = 0, lifetimeFrames = 0;  // lifetimeDots > 0: limited-lifetime dots instead of joint dots
    int noiseDots = 0;
    std::array<double, 3> noiseRegion = {{1.5, 1, 1.5}};  // x walker's half-extents (lateral, vertical, depth)
    bool noisePhase = true;                               // noise dots move at random phases
    std::uint64_t seed = 1;                               // below 2^53, so JavaScript holds it exactly
    StimulusDisplay display = StimulusDisplay::Dots;      // version 1 files have no such field: dots
};

// What the page and the CLI refuse before any work (untrusted manifests and designs).
struct StimulusLimits {
    std::size_t maxDocumentBytes = 8u << 20;
    int maxStimuli = 10000;
    int maxFactors = 16;
    int maxLevels = 1000;
    int maxFramesPerStimulus = 100000;
    int maxDots = 2000;  // walker + noise + lifetime dots of one stimulus
    int maxImageSide = 8192;
};

struct DesignFactor {
    std::string name;
    std::string parameter;            // non-empty: every level is that one parameter's value; else levels are objects
    std::vector<std::string> levels;  // each level as JSON text (kept verbatim for the manifest)
};

struct StimulusDesign {
    std::string baseJson = "{}";  // the base parameters as JSON text
    std::vector<DesignFactor> factors;
    int repetitions = 1;        // each combination this many times, seed + repetition index
    bool fromManifest = false;  // read from a manifest (which carries its design)
    // "feet": "locked" (the stance feet on the ground, synthesis's default) or "free". Absent: locked
    // in a design, free in a manifest (made before the lock was the default: its walks had free feet,
    // and regenerating them locked would break the manifest's hashes).
    bool lockFeet = true;
};

struct DesignedStimulus {
    std::string id;           // "s001", ...
    std::vector<int> levels;  // index of each factor's level
    int repetition = 0;
    StimulusSpec spec;
};

constexpr const char* kDesignFormat = "anechoic-lab-stimulus-design";
constexpr const char* kManifestFormat = "anechoic-lab-stimuli";
constexpr int kStimulusFormatVersion = 2;  // 2: `display` (dots or mannequin); 1 is read as dots

// Parameters from a JSON object over `base` (unknown names, wrong types and values out of range
// throw std::invalid_argument naming the field); the spec as a JSON object of every field.
StimulusSpec specFromJson(const std::string& objectJson, const StimulusSpec& base = {},
                          const std::string& where = "parameters");
std::string specToJson(const StimulusSpec& spec);
// Throws std::invalid_argument naming the parameter that is out of range.
void validateSpec(const StimulusSpec& spec, const StimulusLimits& limits = {});

// A design or a manifest document (it carries its design). Throws InputError naming the file, and
// the line and column for malformed JSON; other formats, newer versions and documents over the
// limits are refused with a message that says so.
StimulusDesign designFromJson(const std::string& text, const std::string& fileName, const StimulusLimits& limits = {});
std::string designToJson(const StimulusDesign& design);
// Every combination of the factors' levels (the last factor varies fastest), times repetitions.
std::vector<DesignedStimulus> expandDesign(const StimulusDesign& design, const StimulusLimits& limits = {});
// The number of stimuli expandDesign would make, without making them (throws past the limit).
long long designCount(const StimulusDesign& design, const StimulusLimits& limits = {});

const char* dotSetName(DotSet set);

// What a manifest promises: the model it was made from and each stimulus's CSV hash.
struct ManifestPromise {
    std::string appVersion, modelSha256;
    std::vector<std::pair<std::string, std::string>> csvSha256;  // id, hash in manifest order
};
// Throws InputError (as designFromJson) for a malformed, oversized or newer manifest, or one whose
// stimuli do not match its own design's expansion.
ManifestPromise manifestPromiseFromJson(const std::string& text, const std::string& fileName,
                                        const StimulusLimits& limits = {});

}  // namespace anechoic
