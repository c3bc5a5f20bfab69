// Embind: whole-body synthesis (wasm/core/synthesis/synthesis.hpp) and model files (model_file.hpp).
// Conversion only.
//   synthesizerFromJson(text) -> Synthesizer       a saved model (anechoic-lab-model JSON)
//   buildSynthesizer(motions, names, options) -> Synthesizer   runs the analysis and builds the model
// Ownership: each returned Synthesizer belongs to the caller, who must call .delete() on it.
// Style values: one number per entry of styles(), in that order (neutral = all zeros).
#include "analysis.hpp"
#include "convert.hpp"
#include "model_file.hpp"
#include "options_from_js.hpp"
#include "plausibility.hpp"
#include "synthesis.hpp"

#include <memory>
#include <stdexcept>

namespace anechoic::bindings {
namespace {

class SynthesizerHandle {
public:
    explicit SynthesizerHandle(SynthesisModel model) : synthesizer_(std::move(model)) {}

    val styles() const {
        val out = val::array();
        for (const std::string& s : synthesizer_.model().styles) out.call<void>("push", s);
        return out;
    }
    std::string neutral() const { return synthesizer_.model().neutral; }
    int pointCount() const { return synthesizer_.model().pointCount(); }
    // Joint names, then "<parent joint>_end" per end site: the points of pointPositions.
    val pointNames() const {
        val out = val::array();
        const Motion& s = synthesizer_.model().skeleton;
        for (const Joint& j : s.joints) out.call<void>("push", j.name);
        for (const EndSite& e : s.endSites) out.call<void>("push", s.joints[e.parent].name + "_end");
        return out;
    }
    // Parent point of each point (-1 for the root): the bones to draw.
    val pointParents() const {
        const Motion& s = synthesizer_.model().skeleton;
        std::vector<int> parents;
        for (const Joint& j : s.joints) parents.push_back(j.parent);
        for (const EndSite& e : s.endSites) parents.push_back(e.parent);
        return copyToTypedArray(parents);
    }
    val pointPositions(const val& styleValues, int framesPerCycle) const {
        return guarded(
            [&] { return copyToTypedArray(synthesizer_.pointPositions(values(styleValues), framesPerCycle)); });
    }
    double cycleSeconds(const val& styleValues) const {
        return guarded([&] { return synthesizer_.cycleSeconds(values(styleValues)); });
    }
    val stride(const val& styleValues) const {
        return guarded([&] {
            const Eigen::Vector3d s = synthesizer_.stride(values(styleValues));
            return copyToTypedArray(s.data(), 3);
        });
    }
    std::string toBvh(const val& styleValues, double cycles, double fps) const {
        return guarded([&] { return synthesisBvh(synthesizer_, values(styleValues), cycles, fps); });
    }
    // `cycles` cycles at `fps` as a Motion handle (the caller deletes it): what toBvh writes, unwritten.
    Motion motion(const val& styleValues, double cycles, double fps) const {
        return guarded([&] { return synthesizer_.motion(values(styleValues), cycles, fps); });
    }
    std::string pointsCsv(const val& styleValues, double cycles, double fps) const {
        return guarded([&] { return synthesisPointsCsv(synthesizer_, values(styleValues), cycles, fps); });
    }
    // One viewer cycle (pointPositions) and its plausibility report from the same poses:
    // {positions, report: JSON text (plausibility.hpp's plausibilityJson)}.
    val reportedCycle(const val& styleValues, int framesPerCycle) const {
        return guarded([&] {
            const ReportedCycle cycle = anechoic::reportedCycle(synthesizer_, values(styleValues), framesPerCycle);
            val out = val::object();
            out.set("positions", copyToTypedArray(cycle.points));
            out.set("report", plausibilityJson(cycle.report));
            return out;
        });
    }
    // The plausibility report (JSON text) of the walk toBvh writes with these arguments.
    std::string report(const val& styleValues, double cycles, double fps) const {
        return guarded([&] {
            const Eigen::VectorXd e = values(styleValues);
            return plausibilityJson(plausibilityReport(synthesizer_, e, synthesizer_.motion(e, cycles, fps)));
        });
    }
    // What the foot lock changes in the walk of these style values: {rows: samples, cols: leg
    // channels, data} (degrees), for a share link; shareLock(e, that) puts it in place of this
    // model's own lock for exactly those values (the link's receiver).
    val lockEffect(const val& styleValues) const {
        return guarded([&] { return matrixToJs(synthesizer_.lockEffect(synthesizer_.blend(values(styleValues)))); });
    }
    void shareLock(const val& styleValues, const val& effect) {
        guarded([&] {
            synthesizer_.shareLock(values(styleValues),
                                   matrixFromJs(effect["data"], effect["rows"].as<int>(), effect["cols"].as<int>()));
        });
    }
    std::string toJson() const {
        return guarded([&] { return synthesisModelToJson(synthesizer_.model()); });
    }
    val notes() const {
        val out = val::array();
        for (const std::string& n : synthesizer_.model().notes) out.call<void>("push", n);
        return out;
    }

private:
    static Eigen::VectorXd values(const val& styleValues) {
        const std::vector<double> v = toDoubles(styleValues);
        return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
    }
    Synthesizer synthesizer_;
};

SynthesizerHandle* synthesizerFromJson(const std::string& text) {
    return guarded([&] { return new SynthesizerHandle(synthesisModelFromJson(text, "model.json")); });
}

// options: the analysis' dataset and separation options (options_from_js.hpp) and gamma; plus referenceTrial,
// harmonics, meanSkeleton (bone offsets averaged over the trials), keepDataStride (a cycle travels the data's
// stride) and freeFeet (no foot lock) of the synthesis. Roles and labels are found automatically (labels from the
// names).
SynthesizerHandle* buildSynthesizer(const val& motions, const val& names, const val& o) {
    return guarded([&] {
        AnalysisOptions a;
        a.dataset = datasetOptionsFrom(o);
        a.separation = separationOptionsFrom(o);
        if (has(o, "gamma")) a.emotion.gamma = o["gamma"].as<double>();
        SynthesisOptions s;
        if (has(o, "referenceTrial")) s.referenceTrial = o["referenceTrial"].as<int>();
        if (has(o, "harmonics")) s.harmonics = o["harmonics"].as<int>();
        if (has(o, "meanSkeleton")) s.meanSkeleton = o["meanSkeleton"].as<bool>();
        const int count = motions["length"].as<int>();
        if (names["length"].as<int>() != count)
            throw std::invalid_argument("buildSynthesizer: one name per motion is needed");
        std::vector<TrialInput> inputs;
        for (int i = 0; i < count; ++i)
            inputs.push_back(TrialInput{names[i].as<std::string>(),
                                        motions[i].as<Motion*>(emscripten::allow_raw_pointers()), std::nullopt,
                                        std::nullopt, ""});
        SynthesisModel model = buildSynthesisModel(analyse(inputs, a), inputs, s);
        if (has(o, "keepDataStride")) model.ground.keepDataStride = o["keepDataStride"].as<bool>();
        if (has(o, "freeFeet")) model.ground.lockFeet = !o["freeFeet"].as<bool>();
        return new SynthesizerHandle(std::move(model));
    });
}

}  // namespace

EMSCRIPTEN_BINDINGS(synthesis) {
    emscripten::class_<SynthesizerHandle>("Synthesizer")
        .function("styles", &SynthesizerHandle::styles)
        .function("neutral", &SynthesizerHandle::neutral)
        .function("pointCount", &SynthesizerHandle::pointCount)
        .function("pointNames", &SynthesizerHandle::pointNames)
        .function("pointParents", &SynthesizerHandle::pointParents)
        .function("pointPositions", &SynthesizerHandle::pointPositions)
        .function("cycleSeconds", &SynthesizerHandle::cycleSeconds)
        .function("stride", &SynthesizerHandle::stride)
        .function("toBvh", &SynthesizerHandle::toBvh)
        .function("pointsCsv", &SynthesizerHandle::pointsCsv)
        .function("motion", &SynthesizerHandle::motion)
        .function("reportedCycle", &SynthesizerHandle::reportedCycle)
        .function("report", &SynthesizerHandle::report)
        .function("lockEffect", &SynthesizerHandle::lockEffect)
        .function("shareLock", &SynthesizerHandle::shareLock)
        .function("toJson", &SynthesizerHandle::toJson)
        .function("notes", &SynthesizerHandle::notes);
    emscripten::function("synthesizerFromJson", &synthesizerFromJson, emscripten::allow_raw_pointers());
    emscripten::function("buildSynthesizer", &buildSynthesizer, emscripten::allow_raw_pointers());
}

}  // namespace anechoic::bindings
