// Embind: the stimulus studio (wasm/core/stimuli/): the same stimulus sets as `anechoic stimuli`.
// Conversion only.
//   stimulusStudioFromJson(modelText) -> StimulusStudio   (the caller must .delete() it)
//     .designCount(designText) -> number                     refuses bad designs with the reader's message
//     .expand(designText) -> [{id, parameters}]              parameters: JSON text of every field
//     .make(designText, index, bvh) -> {id, csv, bvh, csvSha256, bvhSha256, frames, fps, durationSeconds,
//           cycleSeconds, walkerHeightPx, dotSizePx, dots, kinds, screen: Float64Array frames x dots x 2 (px),
//           view, projection: Float64Array(16) column-major (file units -> clip), near, far,
//           body (display mannequin): {jointNames, parents, positions: frames x joints x 3 (file units), dotJoint}}
//     .manifest(designText, modelFile, modelSha256) -> {json, csv}   of the stimuli made so far, by index
//     .manifestPromise(manifestText) -> {appVersion, modelSha256, ids, csvSha256}
//   sha256Hex(text) -> hex;  stimulusAppVersion() -> the version the manifests record
#include "convert.hpp"
#include "diagnostics.hpp"
#include "model_file.hpp"
#include "sha256.hpp"
#include "stimulus_set.hpp"

#include <map>
#include <memory>

#ifndef ANECHOIC_APP_VERSION
#define ANECHOIC_APP_VERSION "unknown"
#endif

namespace anechoic::bindings {
namespace {

template <typename F>
auto readerGuarded(F&& f) -> decltype(f()) {
    return guarded([&] {
        try {
            return f();
        } catch (const InputError& error) {
            throw std::invalid_argument(error.diagnostic().toString());
        }
    });
}

val bodyToJs(const StimulusBody& body) {
    val out = val::object();
    val names = val::array();
    for (const std::string& name : body.jointNames) names.call<void>("push", name);
    out.set("jointNames", names);
    out.set("parents", copyToTypedArray(body.parents));
    std::vector<double> positions(body.position.size());
    for (std::size_t i = 0; i < positions.size(); ++i)
        positions[i] = static_cast<double>(body.position[i]) * kPositionGrid;
    out.set("positions", copyToTypedArray(positions));
    out.set("dotJoint", copyToTypedArray(body.dotJoint));
    return out;
}

class StimulusStudio {
public:
    explicit StimulusStudio(SynthesisModel model) : model_(std::move(model)) {}

    double designCount(const std::string& design) const {
        return readerGuarded(
            [&] { return static_cast<double>(anechoic::designCount(designFromJson(design, "design.json"))); });
    }
    val expand(const std::string& design) const {
        return readerGuarded([&] {
            val out = val::array();
            for (const DesignedStimulus& s : expandDesign(designFromJson(design, "design.json"))) {
                val item = val::object();
                item.set("id", s.id);
                item.set("parameters", specToJson(s.spec));
                out.call<void>("push", item);
            }
            return out;
        });
    }
    val make(const std::string& design, int index, bool bvh) {
        return readerGuarded([&] {
            const std::vector<DesignedStimulus> all = expandDesign(designFromJson(design, "design.json"));
            if (index < 0 || index >= static_cast<int>(all.size()))
                throw std::invalid_argument("no stimulus " + std::to_string(index));
            Stimulus st;
            StimulusRecord r =
                makeStimulusRecord(synthesizerFor(designFromJson(design, "design.json")), all[index], bvh, {}, &st);
            val out = val::object();
            out.set("id", r.stimulus.id);
            out.set("csv", r.csv);
            out.set("bvh", r.bvh);
            out.set("csvSha256", r.csvSha256);
            out.set("bvhSha256", r.bvhSha256);
            out.set("frames", r.frames);
            out.set("fps", r.fps);
            out.set("durationSeconds", r.durationSeconds);
            out.set("cycleSeconds", r.cycleSeconds);
            out.set("walkerHeightPx", r.walkerHeightPx);
            out.set("dotSizePx", r.dotSizePx);
            out.set("dots", r.dots);
            std::vector<int> kinds;
            for (const StimulusDot& d : st.dots) kinds.push_back(static_cast<int>(d.kind));
            out.set("kinds", copyToTypedArray(kinds));
            std::vector<double> screen(st.screen.size());
            for (std::size_t i = 0; i < screen.size(); ++i) screen[i] = static_cast<double>(st.screen[i]) * kScreenGrid;
            out.set("screen", copyToTypedArray(screen));
            const StimulusView view = stimulusView(st, all[index].spec);
            out.set("view", copyToTypedArray(view.view, 16));
            out.set("projection", copyToTypedArray(view.projection, 16));
            out.set("near", view.nearPlane);
            out.set("far", view.farPlane);
            if (!st.body.position.empty()) out.set("body", bodyToJs(st.body));
            r.csv.clear();
            r.bvh.clear();
            made_[index] = std::move(r);
            return out;
        });
    }
    val manifest(const std::string& design, const std::string& modelFile, const std::string& modelSha256) const {
        return readerGuarded([&] {
            const StimulusDesign d = designFromJson(design, "design.json");
            std::vector<StimulusRecord> records;
            bool bvh = false;
            for (const auto& entry : made_) {
                records.push_back(entry.second);
                bvh = bvh || !entry.second.bvhSha256.empty();
            }
            val out = val::object();
            out.set("json", stimulusManifestJson(d, records, {ANECHOIC_APP_VERSION, modelFile, modelSha256, bvh}));
            out.set("csv", stimulusManifestCsv(d, records));
            return out;
        });
    }
    val manifestPromise(const std::string& text) const {
        return readerGuarded([&] {
            const ManifestPromise p = manifestPromiseFromJson(text, "manifest.json");
            val out = val::object();
            out.set("appVersion", p.appVersion);
            out.set("modelSha256", p.modelSha256);
            val ids = val::array(), hashes = val::array();
            for (const auto& [id, hash] : p.csvSha256) {
                ids.call<void>("push", id);
                hashes.call<void>("push", hash);
            }
            out.set("ids", ids);
            out.set("csvSha256", hashes);
            return out;
        });
    }
    void reset() { made_.clear(); }

private:
    // The model with the design's feet (locked or free), made once each.
    const Synthesizer& synthesizerFor(const StimulusDesign& design) {
        std::unique_ptr<Synthesizer>& s = design.lockFeet ? locked_ : free_;
        if (!s) {
            SynthesisModel model = model_;
            model.ground.lockFeet = design.lockFeet;
            s = std::make_unique<Synthesizer>(std::move(model));
        }
        return *s;
    }

    SynthesisModel model_;
    std::unique_ptr<Synthesizer> locked_, free_;
    std::map<int, StimulusRecord> made_;
};

StimulusStudio* stimulusStudioFromJson(const std::string& text) {
    return readerGuarded([&] { return new StimulusStudio(synthesisModelFromJson(text, "model.json")); });
}
std::string sha256OfText(const std::string& text) { return sha256Hex(text); }
std::string appVersion() { return ANECHOIC_APP_VERSION; }

}  // namespace

EMSCRIPTEN_BINDINGS(anechoic_stimuli) {
    emscripten::class_<StimulusStudio>("StimulusStudio")
        .function("designCount", &StimulusStudio::designCount)
        .function("expand", &StimulusStudio::expand)
        .function("make", &StimulusStudio::make)
        .function("manifest", &StimulusStudio::manifest)
        .function("manifestPromise", &StimulusStudio::manifestPromise)
        .function("reset", &StimulusStudio::reset);
    emscripten::function("stimulusStudioFromJson", &stimulusStudioFromJson, emscripten::allow_raw_pointers());
    emscripten::function("sha256Hex", &sha256OfText);
    emscripten::function("stimulusAppVersion", &appVersion);
}

}  // namespace anechoic::bindings
