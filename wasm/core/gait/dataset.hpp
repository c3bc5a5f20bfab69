// The data matrix X of the anechoic model: time-normalised joint-angle trajectories of many
// trials, one row per (sample, degree of freedom), with labels.
//
// Interface for the separation engine (and anyone else consuming X):
//   Dataset d = buildDataset(trials, options);
//   d.X          Eigen::MatrixXd, M x N: M = sampleCount() * dofs.size(), N = options.samples.
//                Row r = sample * dofs.size() + dof (sample-major). Values are joint angles in
//                degrees, NOT mean-removed; one row is one gait cycle of one DoF, periodic
//                (column N would equal column 0), or a whole clip in the non-periodic mode.
//   d.rowMeans   the temporal mean of each row (what the separation removes and adds back).
//   d.rows[r]    {sample, trial, cycle, dof}: trial indexes d.trials (and the input order),
//                dof indexes d.dofs, cycle indexes d.trials[trial].gait.cycles (-1 for a mean
//                cycle or a whole clip).
//   d.trials[t]  per input file: label (actor, style, take), usable or the reason not, gait
//                figures. Unusable trials contribute no rows; they are never silently dropped
//                from d.trials.
#pragma once

#include "anatomy.hpp"
#include "gait_cycles.hpp"
#include "joint_roles.hpp"
#include "motion.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace anechoic {

struct DegreeOfFreedom {
    AngleJoint joint = AngleJoint::HipL;
    AngleComponent component = AngleComponent::Flexion;
    std::string name() const;  // "hip_l.flexion"
    bool operator==(const DegreeOfFreedom& o) const { return joint == o.joint && component == o.component; }
};

// "paper" = flexion of hip, knee, elbow, shoulder and clavicle, left and right (10, the
// paper's choice), "all flexion", "all angles"; or a comma-separated list of names such as
// "hip_l.flexion, knee_r.abduction". Throws std::invalid_argument naming an unknown entry.
std::vector<DegreeOfFreedom> parseDegreesOfFreedom(const std::string& presetOrList);

enum class CycleSelection { Middle, Mean, Every, WholeClip };
const char* cycleSelectionName(CycleSelection selection);  // "middle", "mean", "every", "whole clip"
bool cycleSelectionFromName(const std::string& name, CycleSelection& selection);

struct TrialLabel {
    std::string actor, style, take;
};
// Default rule on the file's base name: "dataset-1_walk_angry_001" -> style angry, take 001;
// "<actor>_<style>_<take>" -> all three; "<style>_<take>"; "<style>". A rule of labels.hpp
// (style_actor_take, actor_style_take, folder, a template such as "{actor}-{style}-{take}",
// a regular expression with named groups) overrides it; a name the rule does not match falls
// back to the default rule and `matched` is false (buildDataset instead marks such a file unusable).
TrialLabel labelFromFileName(const std::string& fileName, const std::string& pattern = "", bool* matched = nullptr);

struct TrialInput {
    std::string name;                // file name: labels come from it
    const Motion* motion = nullptr;  // owned by the caller, must outlive buildDataset
    // Default member initializers, so that {name, &motion} leaves the rest empty without a
    // -Wmissing-field-initializers warning.
    std::optional<JointRoles> roles = std::nullopt;  // edited roles; found automatically when absent
    std::optional<TrialLabel> label = std::nullopt;  // edited label; from the file name when absent
    std::string labelError = {};  // why the file has no label (a label file without its row): unusable
};

// Samples per cycle, the one range every front end reads (CLI, page). 8 keeps 3 harmonics below
// Nyquist for the fit; 10,000 bounds the work per row. buildDataset refuses other values.
struct DatasetLimits {
    int minSamples = 8;
    int maxSamples = 10000;
};
constexpr DatasetLimits datasetLimits() { return {}; }

struct DatasetOptions {
    std::vector<DegreeOfFreedom> dofs = parseDegreesOfFreedom("paper");
    int samples = 100;
    CycleSelection selection = CycleSelection::Middle;
    GaitOptions gait;
    PositionChannels positionChannels = PositionChannels::Auto;
    std::string labelPattern;  // a rule of labels.hpp; empty = the default rule. A file it does not
                               // match is unusable, its reason saying why
    std::string neutralStyle;  // empty = "normal" or "neutral" when a trial has that style
};

struct TrialSummary {
    std::string name;
    TrialLabel label;
    bool usable = false;
    std::string reason;              // why not usable
    std::vector<std::string> notes;  // special handling, in words
    JointRoles roles;
    GaitAnalysis gait;
    bool positionsReplaceOffsets = false;
    int firstSample = -1;  // its samples are firstSample .. firstSample + sampleCount - 1
    int sampleCount = 0;
};

struct RowLabel {
    int sample = 0, trial = 0, cycle = -1, dof = 0;
};

struct Dataset {
    Eigen::MatrixXd X;
    Eigen::VectorXd rowMeans;
    std::vector<RowLabel> rows;
    std::vector<DegreeOfFreedom> dofs;
    std::vector<TrialSummary> trials;
    std::vector<int> sampleTrial;  // trial of each sample
    std::string neutralStyle;
    int samples = 0;
    CycleSelection selection = CycleSelection::Middle;

    int sampleCount() const { return static_cast<int>(sampleTrial.size()); }
    int row(int sample, int dof) const { return sample * static_cast<int>(dofs.size()) + dof; }
};

// Every trial is analysed on its own: a broken or unusable one is reported in `trials`
// and does not stop the others. Throws std::invalid_argument only for bad options.
Dataset buildDataset(const std::vector<TrialInput>& inputs, const DatasetOptions& options = {});

// One trial's normalised samples: dofs.size() x samples per selected cycle (or the mean
// cycle, or the whole clip). Fills `summary` (usable, reason, gait, notes).
std::vector<Eigen::MatrixXd> normalisedSamples(const Motion& motion, const JointRoles& roles,
                                               const DatasetOptions& options, TrialSummary& summary,
                                               std::vector<int>* cycleOfSample = nullptr);

}  // namespace anechoic
