// Whole-body synthesis of emotional walking from a fitted analysis (Omlor & Giese 2007, Eq. 8-9).
//
// For a slider vector e (one value per non-neutral style, any real: blends and exaggerations),
// every per-style quantity Q of the model is Q(e) = Q_neutral + sum_k e_k (Q_k - Q_neutral):
//   - the modelled DoFs (flexions of the analysis): f_d(φ) = mean_d(e) + sum_j a_dj(e) s_j(φP - τ_dj(e))
//     with a(e) = a_0 + C e (the emotion model), τ(e) per-style delays (fitted to the style's mean
//     reconstructed cycle) blended, differences taken on the circle, s_j the learned sources (closed-form Fourier series);
//   - every BVH channel of the reference skeleton: a style's mean gait cycle (rotation channels
//     unwrapped before averaging), held as a Fourier series in the phase φ in [0, 1) (0 = right-foot
//     contact, as the gait stage cuts cycles);
//   - root position channels: per-cycle displacement (the stride, walked at constant speed) plus
//     a periodic residual, so the root speed is stride / cycle duration and feet do not slide;
//   - the cycle duration.
// A pose at phase φ: the base pose from the blended channel cycles, then for each modelled flexion
// the carrying joint is turned about the parent segment's flexion axis (anatomy.hpp's frames of
// the reference trial) by f_d(φ) + calibration_d(φ) - (flexion of the base pose), and the new local rotation is
// written back in that joint's own channel order (euler.hpp). Cost: a few microseconds.
#pragma once

#include "analysis.hpp"
#include "anatomy.hpp"
#include "dataset.hpp"
#include "emotion_model.hpp"
#include "motion.hpp"
#include "separation.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace anechoic {

// A modelled DoF as synthesis applies it.
struct SynthesisDof {
    DegreeOfFreedom dof;
    AngleJointFrames frames;  // of the reference trial
    bool applied = false;     // false: the DoF keeps its base-pose value (reason in the model's notes)
};

struct SynthesisModel {
    // Reference skeleton: joints, offsets, channel layout, end sites of one trial (no frames).
    Motion skeleton;
    std::string referenceTrial;
    bool positionsReplaceOffsets = false;  // how non-root position channels combine with OFFSET
    std::string neutral;
    std::vector<std::string> styles;  // non-neutral: one slider each, the order of e
    std::vector<SynthesisDof> dofs;
    SourceSignals sources;
    Eigen::VectorXd neutralWeights;       // a_0, features = dofs * sources (feature = dof * sources + source)
    Eigen::MatrixXd styleEffects;         // C, features x styles
    // Per style (neutral first, then `styles`): mean delays (features, samples of sources.period),
    // DoF means (dofs), channel mean cycles (channelCount x (harmonics + 1) complex Fourier
    // coefficients c_k, value = Re c_0 + 2 Re sum_k c_k e^{2 pi i k φ}), per-cycle displacement of
    // each channel (0 except root positions), cycle duration (s) and the number of cycles averaged.
    std::vector<Eigen::VectorXd> styleDelays;
    std::vector<Eigen::VectorXd> styleDofMeans;
    std::vector<Eigen::MatrixXcd> channelCycles;
    std::vector<Eigen::VectorXd> channelDisplacement;
    std::vector<double> cycleSeconds;
    std::vector<int> cyclesAveraged;
    // Per style: dofs x (harmonics + 1) Fourier coefficients of (flexion of the style's base pose
    // in the reference trial's segment frames) - (the style's mean measured flexion cycle). The
    // dataset measures each trial in its own frames (the pelvis' up is that trial's mean posture),
    // so the same angle differs between the two by a style-dependent offset; adding it to the
    // model's value makes the synthesised walk, measured like the data, show the model's flexion.
    std::vector<Eigen::MatrixXcd> flexionCalibration;
    int harmonics = 0;
    // Preprocessing the model was fitted with (for the model file and the report).
    int samples = 0;
    std::string cycleSelection;
    double vaf = 0;
    std::vector<std::string> notes;

    int styleCount() const { return static_cast<int>(styles.size()); }
    int channelCount() const { return skeleton.channelCount; }
    // The point count of pointPositions: joints, then end sites.
    int pointCount() const { return static_cast<int>(skeleton.joints.size() + skeleton.endSites.size()); }
};

struct SynthesisOptions {
    int referenceTrial = -1;  // index into the trials; -1 = the first usable neutral trial
    int harmonics = 20;       // of the channel mean cycles (capped below samples / 2)
};

// Throws std::invalid_argument when the analysis has no emotion model, was fitted on whole clips
// (not periodic), `trials` is not the list it was run on, the reference trial is unusable, or a
// style has no trial with the reference skeleton's joints and channel layout.
SynthesisModel buildSynthesisModel(const AnalysisResult& analysis, const std::vector<TrialInput>& trials,
                                   const SynthesisOptions& options = {});

// Everything that depends on e, blended once; poses at any phase are then cheap.
struct BlendedStyle {
    Eigen::VectorXd styleValues;
    // Column c = the Fourier coefficients of channel c (harmonics + 1 rows, contiguous).
    Eigen::MatrixXcd channelCoefficients;
    Eigen::VectorXd displacement;          // per channel, per cycle
    // Column d = coefficients of DoF d's modelled trajectory (bandLimit + 1 rows, mean in row 0).
    Eigen::MatrixXcd dofCoefficients;
    Eigen::MatrixXcd flexionCalibration;   // column d: DoF d's calibration (harmonics + 1 rows)
    Eigen::VectorXd weights;               // a_0 + C e
    Eigen::VectorXd delays;                // features
    double cycleSeconds = 0;
};

class Synthesizer {
public:
    explicit Synthesizer(SynthesisModel model);
    const SynthesisModel& model() const { return model_; }

    // Throws std::invalid_argument when e has the wrong length or is not finite.
    BlendedStyle blend(const Eigen::VectorXd& styleValues) const;

    // Channel values of the frame at `cycles` cycles from the start (any real >= 0; the
    // fractional part is the phase): writes channelCount values.
    void pose(const BlendedStyle& style, double cycles, double* channels) const;
    // The modelled value of DoF d at phase φ (degrees), as the data measure it.
    double dofValue(const BlendedStyle& style, int dof, double phase) const;
    // The flexion the pose gets in the reference trial's segment frames: dofValue + calibration.
    double flexionTarget(const BlendedStyle& style, int dof, double phase) const;

    // One cycle, framesPerCycle frames at phases k / framesPerCycle: frames x pointCount x 3
    // (joints then end sites), the root travelling one stride over the cycle.
    std::vector<double> pointPositions(const Eigen::VectorXd& styleValues, int framesPerCycle) const;
    // `cycles` cycles at `fps` on the reference skeleton (frames cover [0, cycles x duration]).
    Motion motion(const Eigen::VectorXd& styleValues, double cycles, double fps) const;
    double cycleSeconds(const Eigen::VectorXd& styleValues) const;
    // Root displacement per cycle, in the file's coordinates (x, y, z), and its horizontal length.
    Eigen::Vector3d stride(const Eigen::VectorXd& styleValues) const;

private:
    void forwardKinematics(const double* channels, std::vector<Eigen::Quaterniond>& rotations,
                           std::vector<Eigen::Vector3d>* positions, int fromJoint) const;
    Eigen::Vector3d translationOf(int joint, const double* channels) const;

    SynthesisModel model_;
    std::vector<int> rootPositionAxis_;  // per channel: the root position axis 0..2, or -1
    std::vector<int> dofOrder_;          // applied DoFs by child joint (parents first)
};

// BVH text of a synthesised walk (writeBvh), readable by readBvh and three.js BVHLoader.
std::string synthesisBvh(const Synthesizer& synthesizer, const Eigen::VectorXd& styleValues, double cycles, double fps);
// CSV of 3-D joint and end-site positions per frame: header "frame,time,<point>_x,<point>_y,<point>_z,...".
std::string synthesisPointsCsv(const Synthesizer& synthesizer, const Eigen::VectorXd& styleValues, double cycles, double fps);

// The slider vector from "style=value" pairs (unlisted styles 0); throws naming an unknown style.
Eigen::VectorXd styleValuesFrom(const SynthesisModel& model, const std::vector<std::pair<std::string, double>>& values);

}  // namespace anechoic
