// Walks written out (synthesis.hpp): poses of whole cycles, the BVH motion and its CSV of points,
// and slider vectors from style names.
#include "synthesis.hpp"

#include "bvh.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace anechoic {
namespace {

// Exported walks are refused beyond this many frames (a typo in --cycles must not hang the tool).
constexpr double kMaxExportFrames = 1e6;

std::string number(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
}

}  // namespace

std::vector<double> Synthesizer::pointPositions(const Eigen::VectorXd& e, int framesPerCycle) const {
    if (framesPerCycle < 1 || framesPerCycle > 100000)
        throw std::invalid_argument("synthesis: frames per cycle must be 1..100000 (got " +
                                    std::to_string(framesPerCycle) + ")");
    const BlendedStyle b = blend(e);
    const SynthesisModel& m = model_;
    const int joints = static_cast<int>(m.skeleton.joints.size());
    std::vector<double> channels(m.channelCount());
    std::vector<Eigen::Quaterniond> rotations(joints);
    std::vector<Eigen::Vector3d> positions(joints);
    std::vector<double> out;
    out.reserve(static_cast<std::size_t>(framesPerCycle) * m.pointCount() * 3);
    for (int f = 0; f < framesPerCycle; ++f) {
        pose(b, static_cast<double>(f) / framesPerCycle, channels.data());
        forwardKinematics(channels.data(), rotations, &positions, 0);
        for (const Eigen::Vector3d& p : positions) out.insert(out.end(), {p.x(), p.y(), p.z()});
        for (const EndSite& site : m.skeleton.endSites) {
            const Eigen::Vector3d p = positions[site.parent] + rotations[site.parent] * site.offset;
            out.insert(out.end(), {p.x(), p.y(), p.z()});
        }
    }
    return out;
}

Motion Synthesizer::motion(const Eigen::VectorXd& e, double cycles, double fps) const {
    const SynthesisLimits limits = synthesisLimits();
    if (!(cycles >= limits.minCycles && cycles <= limits.maxCycles))
        throw std::invalid_argument("synthesis: cycles must be " + number(limits.minCycles) + ".." +
                                    number(limits.maxCycles) + ", not " + number(cycles));
    if (!(fps >= limits.minFps && fps <= limits.maxFps))
        throw std::invalid_argument("synthesis: fps must be " + number(limits.minFps) + ".." + number(limits.maxFps) +
                                    ", not " + number(fps));
    const BlendedStyle b = blend(e);
    const double frames = std::floor(cycles * b.cycleSeconds * fps + 1e-9) + 1;
    if (frames > kMaxExportFrames)
        throw std::invalid_argument("synthesis: " + std::to_string(static_cast<long long>(frames)) +
                                    " frames asked for; at most " +
                                    std::to_string(static_cast<long long>(kMaxExportFrames)) + " are written");
    Motion out = model_.skeleton;
    out.frameTime = 1.0 / fps;
    out.frameCount = static_cast<int>(frames);
    out.frames.assign(static_cast<std::size_t>(out.frameCount) * out.channelCount, 0.0);
    for (int f = 0; f < out.frameCount; ++f) pose(b, f * out.frameTime / b.cycleSeconds, out.frame(f));
    // Position channels that replace OFFSET: the offsets take their (constant) values, so that
    // readers that add channels to offsets and readers that detect the convention agree on it.
    if (model_.positionsReplaceOffsets)
        for (Joint& joint : out.joints)
            if (joint.parent >= 0)
                for (std::size_t c = 0; c < joint.channels.size(); ++c)
                    if (!isRotation(joint.channels[c]))
                        joint.offset[channelAxis(joint.channels[c])] = out.frame(0)[joint.firstChannel + c];
    return out;
}

std::string synthesisBvh(const Synthesizer& synthesizer, const Eigen::VectorXd& styleValues, double cycles,
                         double fps) {
    return writeBvh(synthesizer.motion(styleValues, cycles, fps));
}

std::string synthesisPointsCsv(const Synthesizer& synthesizer, const Eigen::VectorXd& styleValues, double cycles,
                               double fps) {
    const Motion motion = synthesizer.motion(styleValues, cycles, fps);
    const SkeletonTrack track =
        sampleSkeleton(motion, synthesizer.model().positionsReplaceOffsets ? PositionChannels::ReplaceOffset
                                                                           : PositionChannels::AddToOffset);
    const std::vector<double> points = jointAndEndSitePositions(track, motion);
    std::ostringstream out;
    out << std::setprecision(9) << "frame,time";
    for (const Joint& joint : motion.joints)
        out << ',' << joint.name << "_x," << joint.name << "_y," << joint.name << "_z";
    for (const EndSite& site : motion.endSites) {
        const std::string name = motion.joints[site.parent].name + "_end";
        out << ',' << name << "_x," << name << "_y," << name << "_z";
    }
    out << '\n';
    const std::size_t perFrame = (motion.joints.size() + motion.endSites.size()) * 3;
    for (int f = 0; f < motion.frameCount; ++f) {
        out << f << ',' << f * motion.frameTime;
        for (std::size_t i = 0; i < perFrame; ++i) out << ',' << points[f * perFrame + i];
        out << '\n';
    }
    return out.str();
}

Eigen::VectorXd styleValuesFrom(const SynthesisModel& model,
                                const std::vector<std::pair<std::string, double>>& values) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(model.styleCount());
    for (const auto& [name, value] : values) {
        int index = -1;
        for (int k = 0; k < model.styleCount(); ++k)
            if (model.styles[k] == name) index = k;
        if (index < 0) {
            std::string known;
            for (const std::string& s : model.styles) known += (known.empty() ? "" : ", ") + s;
            throw std::invalid_argument("unknown style '" + name + "' (the model's styles: " + known + "; neutral '" +
                                        model.neutral + "' is all zeros)");
        }
        e[index] = value;
    }
    return e;
}

}  // namespace anechoic
