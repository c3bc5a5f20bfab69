// A whole stimulus set from a design: per stimulus its CSV (and BVH), and manifest.json /
// manifest.csv listing every stimulus with all its parameters, the model's SHA-256, the app version
// and the seeds. A collaborator regenerates the set from the manifest and the model; the SHA-256 of
// every CSV must come out equal (checkManifest). Schema: docs/stimuli.md.
#pragma once

#include "stimulus.hpp"
#include "stimulus_spec.hpp"

#include <string>
#include <vector>

namespace anechoic {

struct StimulusRecord {
    DesignedStimulus stimulus;
    int frames = 0, dots = 0;
    double fps = 0, durationSeconds = 0, cycleSeconds = 0, walkerHeightPx = 0, dotSizePx = 0;
    std::string csv, bvh;  // file contents (bvh empty when not asked for)
    std::string csvSha256, bvhSha256;
};

struct StimulusSetInfo {
    std::string appVersion;
    std::string modelFile = "model.json";
    std::string modelSha256;
    bool bvh = true;
};

// `computed`, when given, receives the stimulus itself (the page draws its screen coordinates).
StimulusRecord makeStimulusRecord(const Synthesizer& synthesizer, const DesignedStimulus& stimulus, bool bvh,
                                  const StimulusLimits& limits = {}, Stimulus* computed = nullptr);
std::string stimulusManifestJson(const StimulusDesign& design, const std::vector<StimulusRecord>& records,
                                 const StimulusSetInfo& info);
std::string stimulusManifestCsv(const StimulusDesign& design, const std::vector<StimulusRecord>& records);

}  // namespace anechoic
