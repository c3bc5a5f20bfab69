// Embind: the compare view's walks (wasm/core/synthesis/reconstruction_motion.hpp) and the rank-n PCA
// reconstruction they are compared with. Conversion only.
//   pcaReconstruction(X, components)  -> Matrix: X^ of PCA with that many components (row means added)
//   reconstructCycle(motion, name, options, sampleOfTrial, reconstructions: Matrix[])
//       -> {original, reconstructions: [...]} as viewer positions (frames x (joints + end sites) x 3),
//          frameCount, frameTime, cycle, startFrame, endFrame, measured (Matrix), applied, notes
//   options: {dofs, samples, selection, unitScale, useLoopingClips, roles: {role: joint} | null},
//   the dataset settings the analysis was run with.
#include "convert.hpp"
#include "options_from_js.hpp"
#include "pca.hpp"
#include "reconstruction_motion.hpp"
#include "trial_input.hpp"

namespace anechoic::bindings {
namespace {

val pcaReconstructionJs(const val& X, int components) {
    return guarded([&] { return matrixToJs(pca(matrixArgument(X), components).reconstruction()); });
}

val viewerPositionsOf(const Motion& motion, bool positionsReplaceOffsets) {
    const SkeletonTrack track = sampleSkeleton(
        motion, positionsReplaceOffsets ? PositionChannels::ReplaceOffset : PositionChannels::AddToOffset);
    return copyToTypedArray(jointAndEndSitePositions(track, motion));
}

val reconstructCycleJs(const Motion& motion, const std::string& name, const val& options, int sampleOfTrial,
                       const val& reconstructions) {
    return guarded([&] {
        TrialInput trial;
        trial.name = name;
        trial.motion = &motion;
        if (has(options, "roles")) trial.roles = rolesFrom(motion, options["roles"]);
        std::vector<Eigen::MatrixXd> rows;
        for (int i = 0; i < reconstructions["length"].as<int>(); ++i)
            rows.push_back(matrixArgument(reconstructions[i]));
        const CycleReconstruction r = reconstructCycle(trial, datasetOptionsFrom(options), sampleOfTrial, rows);
        val out = val::object(), walks = val::array(), notes = val::array();
        out.set("original", viewerPositionsOf(r.original, r.positionsReplaceOffsets));
        for (const Motion& walk : r.reconstructions)
            walks.call<void>("push", viewerPositionsOf(walk, r.positionsReplaceOffsets));
        out.set("reconstructions", walks);
        out.set("frameCount", r.original.frameCount);
        out.set("frameTime", r.original.frameTime);
        out.set("cycle", r.cycle);
        out.set("startFrame", r.startFrame);
        out.set("endFrame", r.endFrame);
        out.set("measured", matrixToJs(r.measured));
        out.set("applied", copyToTypedArray(std::vector<int>(r.applied.begin(), r.applied.end())));
        for (const std::string& note : r.notes) notes.call<void>("push", note);
        out.set("notes", notes);
        return out;
    });
}

}  // namespace

EMSCRIPTEN_BINDINGS(compare) {
    emscripten::function("pcaReconstruction", &pcaReconstructionJs);
    emscripten::function("reconstructCycle", &reconstructCycleJs);
}

}  // namespace anechoic::bindings
