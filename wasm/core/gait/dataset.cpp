#include "dataset.hpp"

#include "detail/text.hpp"
#include "diagnostics.hpp"
#include "labels.hpp"
#include "time_normalise.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace anechoic {
namespace {

using detail::lower;
using detail::split;
using detail::trim;
// The roles an angle needs (both sides where its segment frames use the body's left).
std::vector<BodyRole> rolesForAngle(AngleJoint joint) {
    const int side = static_cast<int>(joint) % 2;
    const auto r = [&](BodyRole left) { return roleAt(static_cast<int>(left) + side); };
    switch (joint) {
        case AngleJoint::HipL:
        case AngleJoint::HipR:
            return {BodyRole::Pelvis, r(BodyRole::HipL), r(BodyRole::KneeL)};
        case AngleJoint::KneeL:
        case AngleJoint::KneeR:
            return {r(BodyRole::HipL), r(BodyRole::KneeL), r(BodyRole::AnkleL)};
        case AngleJoint::AnkleL:
        case AngleJoint::AnkleR:
            return {r(BodyRole::KneeL), r(BodyRole::AnkleL), r(BodyRole::ToeL)};
        case AngleJoint::ShoulderL:
        case AngleJoint::ShoulderR:
            return {BodyRole::Chest, BodyRole::ShoulderL, BodyRole::ShoulderR, r(BodyRole::ElbowL)};
        case AngleJoint::ElbowL:
        case AngleJoint::ElbowR:
            return {BodyRole::Chest, BodyRole::ShoulderL, BodyRole::ShoulderR, r(BodyRole::ElbowL),
                    r(BodyRole::WristL)};
        case AngleJoint::ClavicleL:
        case AngleJoint::ClavicleR:
            return {BodyRole::Chest, BodyRole::ShoulderL, BodyRole::ShoulderR, r(BodyRole::ClavicleL)};
        case AngleJoint::Spine:
            break;
    }
    return {BodyRole::Pelvis, BodyRole::Chest, BodyRole::ShoulderL, BodyRole::ShoulderR};
}

}  // namespace

std::string DegreeOfFreedom::name() const {
    return std::string(angleJointName(joint)) + "." + angleComponentName(component);
}

std::vector<DegreeOfFreedom> parseDegreesOfFreedom(const std::string& presetOrList) {
    const std::string spec = lower(trim(presetOrList));
    std::vector<DegreeOfFreedom> out;
    if (spec == "paper") {
        for (AngleJoint j : {AngleJoint::HipL, AngleJoint::HipR, AngleJoint::KneeL, AngleJoint::KneeR,
                             AngleJoint::ElbowL, AngleJoint::ElbowR, AngleJoint::ShoulderL, AngleJoint::ShoulderR,
                             AngleJoint::ClavicleL, AngleJoint::ClavicleR})
            out.push_back({j, AngleComponent::Flexion});
        return out;
    }
    if (spec == "all flexion" || spec == "all angles") {
        for (int j = 0; j < kAngleJointCount; ++j)
            for (int c = 0; c < (spec == "all flexion" ? 1 : kAngleComponentCount); ++c)
                out.push_back({static_cast<AngleJoint>(j), static_cast<AngleComponent>(c)});
        return out;
    }
    for (const std::string& item : split(spec, ',')) {
        const std::string entry = trim(item);
        if (entry.empty()) continue;
        const std::size_t dot = entry.find('.');
        DegreeOfFreedom dof;
        if (!angleJointFromName(entry.substr(0, dot), dof.joint) ||
            (dot != std::string::npos && !angleComponentFromName(entry.substr(dot + 1), dof.component)))
            throw std::invalid_argument(
                "unknown degree of freedom \"" + entry +
                "\": use joint.component, e.g. knee_l.flexion (joints hip, knee, ankle, shoulder, "
                "elbow, clavicle with _l/_r, and spine; components flexion, abduction, rotation), "
                "or a preset: paper, all flexion, all angles");
        if (std::find(out.begin(), out.end(), dof) == out.end()) out.push_back(dof);
    }
    if (out.empty()) throw std::invalid_argument("no degrees of freedom selected");
    return out;
}

const char* cycleSelectionName(CycleSelection selection) {
    switch (selection) {
        case CycleSelection::Middle:
            return "middle";
        case CycleSelection::Mean:
            return "mean";
        case CycleSelection::Every:
            return "every";
        case CycleSelection::WholeClip:
            return "whole clip";
    }
    return "middle";
}
bool cycleSelectionFromName(const std::string& name, CycleSelection& selection) {
    for (CycleSelection s :
         {CycleSelection::Middle, CycleSelection::Mean, CycleSelection::Every, CycleSelection::WholeClip})
        if (name == cycleSelectionName(s)) {
            selection = s;
            return true;
        }
    return false;
}

std::vector<Eigen::MatrixXd> normalisedSamples(const Motion& motion, const JointRoles& roles,
                                               const DatasetOptions& options, TrialSummary& summary,
                                               std::vector<int>* cycleOfSample) {
    std::vector<Eigen::MatrixXd> out;
    const SkeletonTrack track = sampleSkeleton(motion, options.positionChannels);
    summary.positionsReplaceOffsets = track.positionsReplaceOffsets;
    if (track.positionsReplaceOffsets)
        summary.notes.push_back("position channels of non-root joints equal their offsets: read as replacing them");
    const JointAngles angles = computeJointAngles(motion, track, roles, summary.name);
    summary.gait = analyseGait(track, roles, angles, options.gait);
    for (const std::string& note : summary.gait.notes) summary.notes.push_back(note);
    for (const DegreeOfFreedom& dof : options.dofs) {
        if (angles.available[static_cast<int>(dof.joint)]) continue;
        const std::string missing = missingRolesMessage(roles, motion, rolesForAngle(dof.joint));
        summary.reason =
            "no " + dof.name() + " angle: " + (missing.empty() ? "its segments have no length or coincide" : missing);
        return out;
    }
    const int d = static_cast<int>(options.dofs.size());
    const int loop = summary.gait.loopPeriod;
    auto signal = [&](int dof) {
        const int column = angleColumn(options.dofs[dof].joint, options.dofs[dof].component);
        return [&angles, column, loop](int frame) { return angles.degrees(loop > 0 ? frame % loop : frame, column); };
    };
    auto cycleMatrix = [&](const GaitCycle& c) {
        Eigen::MatrixXd m(d, options.samples);
        for (int k = 0; k < d; ++k) {
            std::vector<double> v = normaliseCycle(signal(k), c.startFrame, c.endFrame, options.samples);
            rotateCycle(v, c.alignPhase);
            m.row(k) = Eigen::Map<const Eigen::RowVectorXd>(v.data(), options.samples);
        }
        return m;
    };
    if (options.selection == CycleSelection::WholeClip) {
        if (motion.frameCount < 2) {
            summary.reason = "the clip has fewer than 2 frames";
            return out;
        }
        Eigen::MatrixXd m(d, options.samples);
        for (int k = 0; k < d; ++k) {
            const std::vector<double> v = normaliseClip(signal(k), motion.frameCount, options.samples);
            m.row(k) = Eigen::Map<const Eigen::RowVectorXd>(v.data(), options.samples);
        }
        out.push_back(m);
        if (cycleOfSample) cycleOfSample->push_back(-1);
        summary.usable = true;
        return out;
    }
    if (!summary.gait.usable) {
        summary.reason = summary.gait.reason;
        return out;
    }
    const std::vector<int> kept = summary.gait.keptCycleIndices();
    if (options.selection == CycleSelection::Every) {
        for (int i : kept) {
            out.push_back(cycleMatrix(summary.gait.cycles[i]));
            if (cycleOfSample) cycleOfSample->push_back(i);
        }
    } else if (options.selection == CycleSelection::Mean) {
        Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(d, options.samples);
        for (int i : kept) mean += cycleMatrix(summary.gait.cycles[i]);
        out.push_back(mean / static_cast<double>(kept.size()));
        if (cycleOfSample) cycleOfSample->push_back(-1);
    } else {
        // The kept cycle whose middle is nearest the clip's middle.
        const double middle = 0.5 * (motion.frameCount - 1);
        int best = kept.front();
        for (int i : kept) {
            const auto distance = [&](int c) {
                return std::abs(0.5 * (summary.gait.cycles[c].startFrame + summary.gait.cycles[c].endFrame) - middle);
            };
            if (distance(i) < distance(best)) best = i;
        }
        out.push_back(cycleMatrix(summary.gait.cycles[best]));
        if (cycleOfSample) cycleOfSample->push_back(best);
    }
    summary.usable = true;
    return out;
}

Dataset buildDataset(const std::vector<TrialInput>& inputs, const DatasetOptions& options) {
    if (options.samples < datasetLimits().minSamples || options.samples > datasetLimits().maxSamples)
        throw std::invalid_argument("samples per cycle must be " + std::to_string(datasetLimits().minSamples) + ".." +
                                    std::to_string(datasetLimits().maxSamples) + ", got " +
                                    std::to_string(options.samples));
    if (options.dofs.empty()) throw std::invalid_argument("no degrees of freedom selected");
    const LabelRule labelRule = parseLabelRule(options.labelPattern);  // a malformed rule throws here
    Dataset data;
    data.dofs = options.dofs;
    data.samples = options.samples;
    data.selection = options.selection;
    std::vector<Eigen::MatrixXd> blocks;
    for (std::size_t t = 0; t < inputs.size(); ++t) {
        const TrialInput& input = inputs[t];
        TrialSummary summary;
        summary.name = input.name;
        FileLabel label = !input.labelError.empty() ? FileLabel{{}, input.labelError}
                          : input.label             ? FileLabel{*input.label, ""}
                                                    : applyLabelRule(labelRule, input.name);
        summary.label = label.label;
        if (!input.motion || !label.ok()) {
            summary.reason = input.motion ? label.error : "no motion";
            data.trials.push_back(summary);
            continue;
        }
        summary.roles = input.roles ? *input.roles : findJointRoles(*input.motion);
        std::vector<int> cycles;
        std::vector<Eigen::MatrixXd> samples;
        try {
            samples = normalisedSamples(*input.motion, summary.roles, options, summary, &cycles);
        } catch (const InputError& error) {
            summary.usable = false;
            summary.reason = error.diagnostic().message;
        }
        if (summary.usable) {
            summary.firstSample = data.sampleCount();
            summary.sampleCount = static_cast<int>(samples.size());
            for (std::size_t s = 0; s < samples.size(); ++s) {
                for (int k = 0; k < static_cast<int>(options.dofs.size()); ++k)
                    data.rows.push_back({data.sampleCount(), static_cast<int>(t), cycles[s], k});
                data.sampleTrial.push_back(static_cast<int>(t));
                blocks.push_back(std::move(samples[s]));
            }
        }
        data.trials.push_back(std::move(summary));
    }
    const int d = static_cast<int>(options.dofs.size());
    data.X.resize(static_cast<Eigen::Index>(blocks.size()) * d, options.samples);
    for (std::size_t s = 0; s < blocks.size(); ++s) data.X.middleRows(static_cast<Eigen::Index>(s) * d, d) = blocks[s];
    data.rowMeans = data.X.rowwise().mean();

    data.neutralStyle = options.neutralStyle;
    if (data.neutralStyle.empty())
        for (const char* candidate : {"normal", "neutral"}) {
            const bool present = std::any_of(data.trials.begin(), data.trials.end(),
                                             [&](const TrialSummary& s) { return lower(s.label.style) == candidate; });
            if (present) {
                data.neutralStyle = candidate;
                break;
            }
        }
    return data;
}

}  // namespace anechoic
