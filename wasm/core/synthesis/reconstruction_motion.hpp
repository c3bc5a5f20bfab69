// Whole-body walks from a model's reconstruction X^ of one trial's rows: the compare view's
// "original / anechoic / PCA" avatars (the paper's validation: with 3 sources PCA shows
// artefacts, the anechoic model does not).
//
// A dataset row is the flexion of one DoF over the trial's selected gait cycle, measured in the
// trial's own segment frames, with its start-to-end drift removed and resampled to N samples
// (dataset.hpp, time_normalise.hpp). The reconstructed walk takes that cycle's frames with every
// BVH channel, and sets each modelled flexion, frame by frame, to
//     measured flexion(frame) + D(phase of the frame),   D = X^ row - X row
// (D interpolated by its trigonometric polynomial), with flexion_setting.hpp as synthesis does.
// So X^ = X gives the original cycle back, and the walk, measured like the data, gives X^: the
// part of the measurement that X cannot hold (the drift, harmonics above N/2 when the cycle has
// more frames than samples) is kept rather than lost.
#pragma once

#include "dataset.hpp"
#include "motion.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace anechoic {

struct CycleReconstruction {
    Motion original;                      // the cycle's frames startFrame .. endFrame - 1 (it loops)
    std::vector<Motion> reconstructions;  // one per X^ given, same skeleton and frames
    int cycle = -1;                       // index into the trial's gait cycles
    int startFrame = 0, endFrame = 0;
    bool positionsReplaceOffsets = false;  // the position-channel convention the angles were measured with
    Eigen::MatrixXd measured;              // DoFs x N: the trial's rows of X for this sample
    std::vector<bool> applied;             // per DoF: set on the walk (false: it keeps its measured value)
    std::vector<std::string> notes;        // why a DoF is not set, and special handling
};

// Sample `sampleOfTrial` (0-based among the trial's samples, as buildDataset orders them) of
// `trial`, cut with `options` exactly as buildDataset does; each reconstruction is DoFs x N (the
// trial's rows of X^ for that sample, with the row means, as SeparationResult::reconstruction).
// With the "mean" selection the walk is the kept cycle nearest the clip's middle (noted).
// Throws std::invalid_argument for the whole-clip selection, an unusable trial (its reason), a
// sample out of range, or a reconstruction of the wrong size or not finite.
CycleReconstruction reconstructCycle(const TrialInput& trial, const DatasetOptions& options, int sampleOfTrial,
                                     const std::vector<Eigen::MatrixXd>& reconstructions);

}  // namespace anechoic
