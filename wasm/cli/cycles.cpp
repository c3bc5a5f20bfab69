// anechoic cycles FILES... — joint roles, gait cycles and joint-angle ranges of walking trials.
#include "anatomy.hpp"
#include "bvh.hpp"
#include "command.hpp"
#include "dataset.hpp"
#include "gait_cycles.hpp"
#include "inputs.hpp"
#include "joint_roles.hpp"
#include "options.hpp"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>

namespace anechoic::cli {
namespace {

int cycles(const std::vector<std::string>& args) {
    std::vector<std::string> files;
    GaitOptions options;
    bool printRoles = false;
    OptionParser parser("cycles", "usage: anechoic cycles [--scale METRES_PER_UNIT] [--loops] [--roles] FILES...",
                        "For each walking trial: the gait cycles found (frames, duration, speed, left-contact phase),\n"
                        "cadence, the unit scale, the range of hip and knee flexion, or why the trial is unusable.\n"
                        "The mean cycle's peak knee flexion and hip flexion range close each file's report.\n",
                        "Exit code 1 when any file is unusable.\n");
    parser
        .real("--scale", "METRES_PER_UNIT", options.unitScale, 0, std::numeric_limits<double>::infinity(), true,
              "metres per file unit (default: inferred from the skeleton)")
        .flag("--loops", options.useLoopingClips, "use a clip that loops as one cycle")
        .flag("--roles", printRoles, "print which joint plays which role");
    try {
        if (!parser.parse(args, files)) {
            std::cout << parser.help();
            return kSuccess;
        }
        if (files.empty()) throw UsageError("no files given");
    } catch (const UsageError& error) {
        return reportUsageError(parser, error);
    }
    int status = kSuccess;
    for (InputFile& file : collectInputs(files)) {
        if (!file.error.empty()) {
            std::cerr << file.name << ": error: " << file.error << '\n';
            status = kInputError;
            continue;
        }
        const std::string& path = file.name;
        const std::string& text = file.text;
        try {
            const Motion motion = readBvh(text, path);
            const JointRoles roles = findJointRoles(motion);
            if (printRoles)
                for (int r = 0; r < kBodyRoleCount; ++r)
                    std::cout << "  " << roleName(roleAt(r)) << " = "
                              << (roles.joint[r] >= 0 ? motion.joints[roles.joint[r]].name : std::string("-")) << " ("
                              << roleSourceName(roles.source[r]) << ")\n";
            const SkeletonTrack track = sampleSkeleton(motion);
            const JointAngles angles = computeJointAngles(motion, track, roles, path);
            const GaitAnalysis gait = analyseGait(track, roles, angles, options);
            std::cout << path << ": " << cycleMethodName(gait.method) << ", " << gait.keptCycles << " cycle(s) kept of "
                      << gait.cycles.size() << ", up (" << angles.body.up.transpose() << "), leg "
                      << angles.body.legLength << " units, scale " << gait.unitScale << " m/unit"
                      << (gait.unitScaleInferred ? " (inferred)" : "")
                      << (angles.positionsReplaceOffsets ? ", position channels replace offsets" : "") << '\n';
            for (const std::string& note : gait.notes) std::cout << "  note: " << note << '\n';
            for (const GaitCycle& c : gait.cycles) {
                double kneeMax[2] = {-1e9, -1e9}, hipMin[2] = {1e9, 1e9}, hipMax[2] = {-1e9, -1e9};
                for (int f = c.startFrame; f <= c.endFrame; ++f)
                    for (int s = 0; s < 2; ++s) {
                        const auto side = [&](AngleJoint j) {
                            return static_cast<AngleJoint>(static_cast<int>(j) + s);
                        };
                        kneeMax[s] =
                            std::max(kneeMax[s], angles.at(f, side(AngleJoint::KneeL), AngleComponent::Flexion));
                        const double hip = angles.at(f, side(AngleJoint::HipL), AngleComponent::Flexion);
                        hipMin[s] = std::min(hipMin[s], hip);
                        hipMax[s] = std::max(hipMax[s], hip);
                    }
                std::cout << "  frames " << c.startFrame << ".." << c.endFrame << "  " << c.duration << " s  "
                          << c.speed << " m/s  " << footName(c.startFoot) << "-foot cycle, other foot at "
                          << c.otherContactPhase << "  knee max L/R " << kneeMax[0] << "/" << kneeMax[1] << "  hip L "
                          << hipMin[0] << ".." << hipMax[0] << "  R " << hipMin[1] << ".." << hipMax[1]
                          << (c.kept ? "" : "  dropped: " + c.rejection) << '\n';
            }
            if (gait.usable) {
                DatasetOptions mean;
                mean.selection = CycleSelection::Mean;
                mean.gait = options;
                mean.dofs = parseDegreesOfFreedom("hip_l, hip_r, knee_l, knee_r");
                TrialSummary summary;
                const Eigen::MatrixXd m = normalisedSamples(motion, roles, mean, summary).front();
                std::cout << "  cycle " << gait.cycleDuration << " s, cadence " << gait.cadence << " steps/min, speed "
                          << gait.speed << " m/s; mean cycle: knee peak L/R " << m.row(2).maxCoeff() << "/"
                          << m.row(3).maxCoeff() << " deg, hip L " << m.row(0).minCoeff() << ".." << m.row(0).maxCoeff()
                          << " R " << m.row(1).minCoeff() << ".." << m.row(1).maxCoeff() << " deg\n";
            } else {
                std::cout << "  unusable: " << gait.reason << '\n';
                status = kInputError;
            }
        } catch (const InputError& error) {
            std::cerr << error.diagnostic().toString() << '\n';
            status = kInputError;
        }
    }
    return status;
}

const RegisterCommand registered{
    {"cycles", "gait cycles, cadence, speed and joint-angle ranges of walking trials", cycles}};

}  // namespace
}  // namespace anechoic::cli
