// Model files: save -> load gives identical poses and an identical document; a newer version,
// another format, malformed JSON and missing or wrong fields are refused with clear messages.
#include "analysis.hpp"
#include "bvh.hpp"
#include "demo_corpus.hpp"
#include "diagnostics.hpp"
#include "model_file.hpp"

#include "trial_sets.hpp"

#include <gtest/gtest.h>

#include <memory>

using namespace anechoic;

namespace {

const SynthesisModel& fittedModel() {
    static const SynthesisModel model = [] {
        const anechoic::testing::ParsedTrials trials = anechoic::testing::demoTrials(2, 2);
        AnalysisOptions o;
        o.separation.sources = 2;
        o.separation.positive = true;
        o.separation.restarts = 1;
        o.separation.maxIterations = 15;
        o.separation.seed = 3;
        return buildSynthesisModel(analyse(trials.inputs, o), trials.inputs);
    }();
    return model;
}

std::string messageOf(const std::string& text) {
    try {
        synthesisModelFromJson(text, "m.json");
    } catch (const InputError& error) {
        return error.diagnostic().toString();
    }
    return "";
}

}  // namespace

TEST(ModelFile, SaveLoadGivesIdenticalPosesAndDocument) {
    const std::string json = synthesisModelToJson(fittedModel());
    EXPECT_NE(json.find("\"format\": \"anechoic-lab-model\""), std::string::npos);
    const SynthesisModel loaded = synthesisModelFromJson(json);
    EXPECT_EQ(synthesisModelToJson(loaded), json);
    const Synthesizer a(fittedModel()), b(loaded);
    for (const Eigen::VectorXd& e :
         {Eigen::VectorXd(Eigen::VectorXd::Zero(4)), Eigen::VectorXd(Eigen::VectorXd::LinSpaced(4, -1, 2))}) {
        EXPECT_EQ(a.pointPositions(e, 24), b.pointPositions(e, 24));
        EXPECT_EQ(synthesisBvh(a, e, 2, 30), synthesisBvh(b, e, 2, 30));
    }
    EXPECT_TRUE(loaded.ground.available);
    EXPECT_EQ(loaded.ground.feet[0].size(), fittedModel().ground.feet[0].size());
    EXPECT_EQ(loaded.translationJoint, fittedModel().translationJoint);
    EXPECT_EQ(loaded.styles, fittedModel().styles);
    EXPECT_EQ(loaded.referenceTrial, fittedModel().referenceTrial);
}

TEST(ModelFile, RefusesANewerVersion) {
    std::string json = synthesisModelToJson(fittedModel());
    json.replace(json.find("\"version\": 1"), 12, "\"version\": 2");
    const std::string message = messageOf(json);
    EXPECT_NE(message.find("m.json"), std::string::npos) << message;
    EXPECT_NE(message.find("version 2 is newer"), std::string::npos) << message;
}

TEST(ModelFile, RefusesOtherFormatsAndBrokenDocuments) {
    EXPECT_NE(messageOf(R"({"format": "anechoic-inspect", "version": 1})").find("not an Anechoic Lab model"),
              std::string::npos);
    EXPECT_NE(messageOf("[1, 2]").find("not an Anechoic Lab model"), std::string::npos);
    EXPECT_NE(
        messageOf(R"({"format": "anechoic-lab-model", "version": "1"})").find("\"version\" must be a positive integer"),
        std::string::npos);
    // Malformed JSON: line and column of the problem.
    const std::string broken = messageOf("{\n  \"format\": \"anechoic-lab-model\",\n  \"version\": 1,,\n}");
    EXPECT_EQ(broken.rfind("m.json:3:", 0), 0u) << broken;
    // A missing field is named, and so is a table of the wrong size.
    std::string json = synthesisModelToJson(fittedModel());
    std::string noSources = json;
    noSources.replace(noSources.find("\"sources\""), 9, "\"sourcez\"");
    EXPECT_NE(messageOf(noSources).find("no field 'sources'"), std::string::npos) << messageOf(noSources);
    std::string badStyle = json;
    badStyle.replace(badStyle.find("\"styles\": ["), 11, "\"styles\": [\"extra\",");
    EXPECT_FALSE(messageOf(badStyle).empty());
    EXPECT_NO_THROW(synthesisModelFromJson(json));
}

TEST(ModelFile, AModelWithoutGroundContactLoadsAndWalksAtConstantSpeed) {
    // Files written before ground contact have no "ground" field: the root then travels at
    // constant speed (the stride the data walked), as those files were synthesised.
    const std::string json = synthesisModelToJson(fittedModel());
    std::string old = json;
    const std::size_t at = old.find("\"ground\"");
    ASSERT_NE(at, std::string::npos);
    old.replace(at, 8, "\"unused\"");
    const SynthesisModel loaded = synthesisModelFromJson(old);
    EXPECT_FALSE(loaded.ground.available);
    SynthesisModel constant = fittedModel();
    constant.ground.available = false;
    const Eigen::VectorXd e = Eigen::VectorXd::Zero(4);
    EXPECT_EQ(synthesisBvh(Synthesizer(loaded), e, 1, 30), synthesisBvh(Synthesizer(constant), e, 1, 30));
    std::string wrongFoot = json;
    wrongFoot.replace(wrongFoot.find("\"joint\": "), 9, "\"joint\": 999");
    EXPECT_NE(messageOf(wrongFoot).find("foot point"), std::string::npos) << messageOf(wrongFoot);
}
