// The full-body anechoic model of a synthesis model (FullBodySummary in synthesis.hpp).
#pragma once

#include "emotion_model.hpp"
#include "synthesis.hpp"

#include <Eigen/Core>

#include <vector>

namespace anechoic::detail {

struct FullBodyInputs {
    // Per dataset sample: its cycle of every channel of the reference layout (channels x N,
    // heading-free, rotation channels unwrapped on one branch); empty = the sample is left out.
    const std::vector<Eigen::MatrixXd>& sampleCycles;
    const EmotionTrials& labels;  // the analysis's: styles, actors, folds and neutral per sample
    bool actorOffsets = false;
    int sources = 3;
    bool positive = true;
};

// Fits the model, fills model.fullBody and replaces the rotation rows of every style's
// channelCycles (model.perStyle, neutral first then model.styles) with the model's trajectory.
// Throws std::invalid_argument when a style has no sample with the reference's layout.
void fitFullBody(SynthesisModel& model, const FullBodyInputs& in, const SynthesisOptions& options);

}  // namespace anechoic::detail
