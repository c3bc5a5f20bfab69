// Designs (factors x levels) expand to every combination; manifests list every stimulus with its
// parameters and hashes and regenerate to the same CSV bytes; untrusted documents (malformed JSON,
// other formats, newer versions, oversized, tampered) are refused with a message naming the problem.
#include "analysis.hpp"
#include "diagnostics.hpp"
#include "sha256.hpp"
#include "stimulus_set.hpp"
#include "synthesis.hpp"

#include "trial_sets.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <set>

using namespace anechoic;

namespace {

const Synthesizer& synthesizer() {
    static const anechoic::testing::ParsedTrials corpus = anechoic::testing::demoTrials(2, 1);
    static const AnalysisResult analysis = analyse(corpus.inputs, anechoic::testing::quickAnalysisOptions());
    static const Synthesizer s(buildSynthesisModel(analysis, corpus.inputs));
    return s;
}

const char* const kDesign = R"({"format": "anechoic-lab-stimulus-design", "version": 1,
  "base": {"duration": 0.5, "durationUnit": "s", "fps": 30, "seed": 5},
  "factors": [
    {"name": "angry", "parameter": "style.angry", "levels": [0, 0.5, 1]},
    {"name": "view", "parameter": "azimuthDeg", "levels": [0, 90]},
    {"name": "manipulation", "levels": [{}, {"spatialScramble": true, "noiseDots": 5}]}],
  "repetitions": 1})";

std::string refusal(const std::string& text) {
    try {
        designFromJson(text, "design.json");
    } catch (const InputError& error) {
        return error.diagnostic().toString();
    }
    return "";
}

}  // namespace

TEST(StimulusDesign, ExpandsEveryCombinationLastFactorFastest) {
    const StimulusDesign design = designFromJson(kDesign, "design.json");
    EXPECT_EQ(designCount(design), 12);
    const std::vector<DesignedStimulus> stimuli = expandDesign(design);
    ASSERT_EQ(stimuli.size(), 12u);
    EXPECT_EQ(stimuli[0].id, "s001");
    EXPECT_EQ(stimuli[11].id, "s012");
    EXPECT_EQ(stimuli[1].levels, std::vector<int>({0, 0, 1}));
    EXPECT_TRUE(stimuli[1].spec.spatialScramble);
    EXPECT_EQ(stimuli[1].spec.noiseDots, 5);
    EXPECT_EQ(stimuli[2].spec.azimuthDeg, 90);
    EXPECT_EQ(stimuli[11].spec.style.at("angry"), 1.0);
    EXPECT_EQ(stimuli[11].spec.fps, 30);
    std::set<std::string> distinct;
    for (const auto& s : stimuli) distinct.insert(specToJson(s.spec));
    EXPECT_EQ(distinct.size(), 12u);
    StimulusDesign repeated = design;
    repeated.repetitions = 3;
    const std::vector<DesignedStimulus> three = expandDesign(repeated);
    ASSERT_EQ(three.size(), 36u);
    EXPECT_EQ(three[0].spec.seed, 5u);
    EXPECT_EQ(three[2].spec.seed, 7u);
    EXPECT_EQ(three[2].repetition, 2);
}

TEST(StimulusDesign, RefusesBadDocumentsWithAMessage) {
    EXPECT_NE(refusal("{\"format\": \"anechoic-lab-stimulus-design\",\n \"version\": 1,, }").find("design.json:2:"),
              std::string::npos);
    // Found by fuzzing: a number beyond double's range threw nlohmann's out_of_range, not a parse error.
    EXPECT_NE(refusal(R"({"format": "anechoic-lab-stimulus-design", "version": 1, "base": {"fps": 1e316}})")
                  .find("design.json: error: not valid JSON: [json.exception.out_of_range.406] number overflow"),
              std::string::npos);
    EXPECT_NE(refusal(R"({"format": "anechoic-lab-model", "version": 1})").find("is not anechoic-lab-stimulus-design"),
              std::string::npos);
    EXPECT_NE(refusal(R"({"format": "anechoic-lab-stimuli", "version": 3})").find("newer"), std::string::npos);
    EXPECT_NE(refusal(R"({"format": "anechoic-lab-stimulus-design", "version": 1, "base": {"fsp": 60}})")
                  .find("base.fsp: is not a stimulus parameter"),
              std::string::npos);
    EXPECT_NE(
        refusal(R"({"format": "anechoic-lab-stimulus-design", "version": 1, "base": {"seed": -1}})").find("base.seed"),
        std::string::npos);
    EXPECT_NE(refusal(R"({"format": "anechoic-lab-stimulus-design", "version": 1, "factors": [{"name": "v",
                 "parameter": "dotSet", "levels": ["johansson13", "triangle"]}]})")
                  .find("factors[0].levels[1].dotSet: 'triangle' is not one of"),
              std::string::npos);
    std::string many = R"({"format": "anechoic-lab-stimulus-design", "version": 1, "factors": [)";
    for (int f = 0; f < 5; ++f)
        many += std::string(f ? "," : "") + R"({"name": "f", "parameter": "speed", "levels": [1,2,3,4,5,6,7,8,9,10]})";
    EXPECT_NE(refusal(many + "]}").find("more than 10000 stimuli"), std::string::npos);
    EXPECT_NE(refusal(std::string(9u << 20, ' ')).find("bytes, more than"), std::string::npos);
    StimulusDesign invalid = designFromJson(R"({"format": "anechoic-lab-stimulus-design", "version": 1,
        "base": {"fps": 0}})",
                                            "d.json");
    EXPECT_THROW(expandDesign(invalid), std::invalid_argument) << "fps 0 refused at expansion";
}

// The feet a set was made with travel in its manifest: regenerating it uses them, whatever
// synthesis's default. A manifest without the field was made before the lock was the default, so
// free feet; a design without it gets the default (locked).
TEST(StimulusManifest, KeepsTheFeetItWasMadeWith) {
    const auto synthesizerWith = [](bool lockFeet) {
        SynthesisModel model = synthesizer().model();
        model.ground.lockFeet = lockFeet;
        return Synthesizer(std::move(model));
    };
    const Synthesizer locked = synthesizerWith(true), free = synthesizerWith(false);
    EXPECT_TRUE(designFromJson(kDesign, "design.json").lockFeet);
    nlohmann::json freeDesign = nlohmann::json::parse(kDesign);
    freeDesign["feet"] = "free";
    const StimulusDesign design = designFromJson(freeDesign.dump(), "design.json");
    ASSERT_FALSE(design.lockFeet);
    const std::vector<DesignedStimulus> stimuli = expandDesign(design);
    std::vector<StimulusRecord> records;
    for (const DesignedStimulus& s : stimuli) records.push_back(makeStimulusRecord(free, s, false));
    EXPECT_NE(makeStimulusRecord(locked, stimuli[2], false).csvSha256, records[2].csvSha256)
        << "angry 1 in place: locked and free feet give other dots";
    const std::string manifest = stimulusManifestJson(design, records, {"0.1.0", "model.json", "x", false});
    EXPECT_EQ(nlohmann::json::parse(manifest)["design"]["feet"], "free");
    EXPECT_FALSE(designFromJson(manifest, "manifest.json").lockFeet);
    nlohmann::json old = nlohmann::json::parse(manifest);
    old["design"].erase("feet");
    EXPECT_FALSE(designFromJson(old.dump(), "manifest.json").lockFeet) << "a manifest from before the field";
    freeDesign["feet"] = "flying";
    EXPECT_NE(refusal(freeDesign.dump()).find("feet: 'flying' is not locked or free"), std::string::npos);
}

TEST(StimulusManifest, RegeneratesEqualHashesAndRefusesTampering) {
    const StimulusDesign design = designFromJson(kDesign, "design.json");
    std::vector<StimulusRecord> records;
    for (const DesignedStimulus& s : expandDesign(design))
        records.push_back(makeStimulusRecord(synthesizer(), s, true));
    StimulusSetInfo info{"0.1.0", "model.json", sha256Hex("model"), true};
    const std::string manifest = stimulusManifestJson(design, records, info);
    const ManifestPromise promise = manifestPromiseFromJson(manifest, "manifest.json");
    EXPECT_EQ(promise.modelSha256, sha256Hex("model"));
    ASSERT_EQ(promise.csvSha256.size(), 12u);
    // The manifest's design regenerates every CSV to the byte.
    const std::vector<DesignedStimulus> again = expandDesign(designFromJson(manifest, "manifest.json"));
    for (std::size_t i = 0; i < again.size(); ++i) {
        const StimulusRecord r = makeStimulusRecord(synthesizer(), again[i], false);
        EXPECT_EQ(r.csvSha256, promise.csvSha256[i].second) << again[i].id;
        EXPECT_EQ(r.csvSha256, sha256Hex(records[i].csv));
    }
    const std::string csv = stimulusManifestCsv(design, records);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 13);
    EXPECT_NE(csv.find("s012,0,5,15,30.0,0.5,s012.csv," + records[11].csvSha256), std::string::npos);

    nlohmann::json doc = nlohmann::json::parse(manifest);
    doc["stimuli"][3]["parameters"]["azimuthDeg"] = 45;
    EXPECT_THROW(manifestPromiseFromJson(doc.dump(), "m.json"), InputError) << "parameters not from the design";
    doc = nlohmann::json::parse(manifest);
    doc["stimuli"].erase(doc["stimuli"].begin());
    EXPECT_THROW(manifestPromiseFromJson(doc.dump(), "m.json"), InputError) << "a stimulus missing";
    doc = nlohmann::json::parse(manifest);
    doc["stimuli"][0]["sha256"] = 7;
    EXPECT_THROW(manifestPromiseFromJson(doc.dump(), "m.json"), InputError);
    EXPECT_THROW(manifestPromiseFromJson(kDesign, "design.json"), InputError) << "a design is not a manifest";

    // A version-1 manifest (before `display`) is still read, as dots, with the same hashes.
    doc = nlohmann::json::parse(manifest);
    EXPECT_EQ(doc["version"], 2);
    EXPECT_EQ(doc["stimuli"][0]["parameters"]["display"], "dots");
    doc["version"] = 1;
    for (auto& st : doc["stimuli"]) st["parameters"].erase("display");
    EXPECT_EQ(manifestPromiseFromJson(doc.dump(), "old.json").csvSha256, promise.csvSha256);
    doc["stimuli"][0]["parameters"]["display"] = "mannequin";
    EXPECT_THROW(manifestPromiseFromJson(doc.dump(), "m.json"), InputError) << "a display its design does not give";
}
