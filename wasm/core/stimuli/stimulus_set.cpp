#include "stimulus_set.hpp"

#include "diagnostics.hpp"
#include "sha256.hpp"

#include <nlohmann/json.hpp>

#include <set>

namespace anechoic {
namespace {

using nlohmann::json;

std::string csvField(const std::string& v) {
    if (v.find_first_of(",\"\n") == std::string::npos) return v;
    std::string out = "\"";
    for (char c : v) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

}  // namespace

StimulusRecord makeStimulusRecord(const Synthesizer& synthesizer, const DesignedStimulus& stimulus, bool bvh,
                                  const StimulusLimits& limits, Stimulus* computed) {
    Stimulus st = computeStimulus(synthesizer, stimulus.spec, limits);
    StimulusRecord r;
    r.stimulus = stimulus;
    r.frames = st.frameCount;
    r.dots = st.dotCount();
    r.fps = st.fps;
    r.durationSeconds = st.durationSeconds;
    r.cycleSeconds = st.cycleSeconds;
    r.walkerHeightPx = st.walkerHeightPx;
    r.dotSizePx = st.dotSizePx;
    r.csv = stimulusCsv(st, stimulus.id, stimulus.spec);
    r.csvSha256 = sha256Hex(r.csv);
    if (bvh) {
        r.bvh = stimulusBvh(synthesizer, stimulus.spec, st);
        r.bvhSha256 = sha256Hex(r.bvh);
    }
    if (computed) *computed = std::move(st);
    return r;
}

std::string stimulusManifestJson(const StimulusDesign& design, const std::vector<StimulusRecord>& records,
                                 const StimulusSetInfo& info) {
    json stimuli = json::array();
    for (const StimulusRecord& r : records) {
        const DesignedStimulus& s = r.stimulus;
        json levels = json::object();
        for (std::size_t f = 0; f < design.factors.size(); ++f)
            levels[design.factors[f].name] = json::parse(design.factors[f].levels[s.levels[f]]);
        json files = {{"csv", s.id + ".csv"}};
        json hashes = {{"csv", r.csvSha256}};
        if (info.bvh) {
            files["bvh"] = s.id + ".bvh";
            hashes["bvh"] = r.bvhSha256;
        }
        stimuli.push_back({{"id", s.id},
                           {"levels", levels},
                           {"repetition", s.repetition},
                           {"seed", s.spec.seed},
                           {"frames", r.frames},
                           {"fps", r.fps},
                           {"durationSeconds", r.durationSeconds},
                           {"cycleSeconds", r.cycleSeconds},
                           {"walkerHeightPx", r.walkerHeightPx},
                           {"dotSizePx", r.dotSizePx},
                           {"dots", r.dots},
                           {"parameters", json::parse(specToJson(s.spec))},
                           {"files", files},
                           {"sha256", hashes}});
    }
    json doc = {{"format", kManifestFormat},
                {"version", kStimulusFormatVersion},
                {"app", {{"name", "Anechoic Lab"}, {"version", info.appVersion}}},
                {"model", {{"file", info.modelFile}, {"sha256", info.modelSha256}}},
                {"grid", {{"positionFileUnits", kPositionGrid}, {"screenPx", kScreenGrid}}},
                {"design", json::parse(designToJson(design))},
                {"stimuli", stimuli}};
    doc["design"].erase("format");
    doc["design"].erase("version");
    return doc.dump(2) + "\n";
}

std::string stimulusManifestCsv(const StimulusDesign& design, const std::vector<StimulusRecord>& records) {
    // Columns: identity and timing, the factors' levels, then every parameter (style values by name).
    std::set<std::string> styles;
    for (const StimulusRecord& r : records)
        for (const auto& entry : r.stimulus.spec.style) styles.insert(entry.first);
    std::vector<std::string> keys;
    const json first = records.empty() ? json::object() : json::parse(specToJson(records[0].stimulus.spec));
    for (auto it = first.begin(); it != first.end(); ++it)
        if (it.key() != "style") keys.push_back(it.key());
    std::string out = "id,repetition,seed,frames,fps,duration_s,csv,csv_sha256,bvh,bvh_sha256";
    for (const DesignFactor& f : design.factors) out += ",factor:" + csvField(f.name);
    for (const std::string& s : styles) out += ",style." + csvField(s);
    for (const std::string& k : keys) out += "," + k;
    out += '\n';
    for (const StimulusRecord& r : records) {
        const DesignedStimulus& s = r.stimulus;
        out += s.id + ',' + std::to_string(s.repetition) + ',' + std::to_string(s.spec.seed) + ',' +
               std::to_string(r.frames) + ',' + json(r.fps).dump() + ',' + json(r.durationSeconds).dump() + ',' + s.id +
               ".csv," + r.csvSha256 + ',' + (r.bvhSha256.empty() ? "" : s.id + ".bvh") + ',' + r.bvhSha256;
        for (std::size_t f = 0; f < design.factors.size(); ++f)
            out += ',' + csvField(design.factors[f].levels[s.levels[f]]);
        for (const std::string& name : styles) {
            const auto it = s.spec.style.find(name);
            out += ',' + (it == s.spec.style.end() ? std::string("0") : json(it->second).dump());
        }
        const json parameters = json::parse(specToJson(s.spec));
        for (const std::string& k : keys) {
            const json& v = parameters[k];
            out += ',' + csvField(v.is_string() ? v.get<std::string>() : v.dump());
        }
        out += '\n';
    }
    return out;
}

}  // namespace anechoic
