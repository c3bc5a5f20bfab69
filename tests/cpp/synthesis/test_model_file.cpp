// Model files: save -> load gives identical poses and an identical document; a newer version,
// another format, malformed JSON and missing or wrong fields are refused with clear messages.
#include "analysis.hpp"
#include "bvh.hpp"
#include "demo_corpus.hpp"
#include "diagnostics.hpp"
#include "model_file.hpp"

#include "trial_sets.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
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

namespace {

using nlohmann::json;

// Every place of the document as (path in the readers' notation, JSON pointer): each object
// field, and the first and last element of each array (the tables are too many to try all).
void placesOf(const json& value, const std::string& path, const json::json_pointer& pointer,
              std::vector<std::pair<std::string, json::json_pointer>>& out) {
    if (value.is_object()) {
        for (const auto& [key, child] : value.items()) {
            const std::string place = path.empty() ? key : path + "." + key;
            out.emplace_back(place, pointer / key);
            placesOf(child, place, pointer / key, out);
        }
    } else if (value.is_array() && !value.empty()) {
        for (std::size_t i : {std::size_t{0}, value.size() - 1}) {
            const std::string place = path + "[" + std::to_string(i) + "]";
            out.emplace_back(place, pointer / i);
            placesOf(value[i], place, pointer / i, out);
            if (value.size() == 1) break;
        }
    }
}

// Loads `doc` and returns "" or the error message; fails the test on anything but an InputError.
std::string loadMessage(const json& doc) {
    try {
        synthesisModelFromJson(doc.dump(), "m.json");
        return "";
    } catch (const InputError& error) {
        return error.diagnostic().toString();
    } catch (const std::exception& error) {
        ADD_FAILURE() << "not an InputError: " << error.what();
        return "?";
    }
}

}  // namespace

TEST(ModelFile, EveryWrongTypeIsNamedWithItsPath) {
    const json doc = json::parse(synthesisModelToJson(fittedModel()));
    std::vector<std::pair<std::string, json::json_pointer>> places;
    placesOf(doc, "", json::json_pointer(), places);
    int tried = 0;
    for (const auto& [path, pointer] : places) {
        const json& original = doc.at(pointer);
        if (path == "format" || path == "version" || original.is_structured() || original.is_null()) continue;
        json wrong = doc;
        // A number or a flag becomes a string; a string becomes a number.
        wrong.at(pointer) = original.is_string() ? json(7) : json("x");
        const std::string message = loadMessage(wrong);
        ++tried;
        EXPECT_EQ(message.rfind("m.json: error: model file: " + path + " is not ", 0), 0u) << path << ": " << message;
    }
    EXPECT_GT(tried, 100);
}

TEST(ModelFile, EveryMissingFieldIsNamedOrOptional) {
    const json doc = json::parse(synthesisModelToJson(fittedModel()));
    std::vector<std::pair<std::string, json::json_pointer>> places;
    placesOf(doc, "", json::json_pointer(), places);
    // Fields that files written before them lack (docs/synthesis.md).
    const std::vector<std::string> optional{"skeleton.translationJoint",
                                            "skeleton.skeletonTrials",
                                            "ground",
                                            "ground.keepDataStride",
                                            "jointRange",
                                            "notes"};
    int tried = 0;
    for (const auto& [path, pointer] : places) {
        if (pointer.back().find_first_not_of("0123456789") == std::string::npos) continue;  // array elements
        json missing = doc;
        missing.at(pointer.parent_pointer()).erase(pointer.back());
        const std::string message = loadMessage(missing);
        ++tried;
        const bool spread = pointer.back() == "strideRange" || pointer.back() == "speedRange";  // any perStyle[i]
        if (spread || std::find(optional.begin(), optional.end(), path) != optional.end()) {
            EXPECT_EQ(message, "") << path;
        } else if (path == "format" || path == "version") {
            EXPECT_NE(message.find(path == "format" ? "not an Anechoic Lab model" : "\"version\" must be"),
                      std::string::npos)
                << message;
        } else {
            EXPECT_NE(message.find("has no field '" + pointer.back() + "'"), std::string::npos)
                << path << ": " << message;
        }
    }
    EXPECT_GT(tried, 60);
}

TEST(ModelFile, ExtremeValuesAreRefusedOrLoadedNeverThrownPast) {
    // Every number of the document (first and last of each table) as values that break sizes,
    // indices and int conversions: only InputError may come out, and a refusal names the part of
    // the document (or the synthesizer's check that refused it).
    const json doc = json::parse(synthesisModelToJson(fittedModel()));
    std::vector<std::pair<std::string, json::json_pointer>> places;
    placesOf(doc, "", json::json_pointer(), places);
    // Integers (indices, counts, sizes) get the values that break them; the other numbers 1e300.
    const std::vector<json> integers{
        json(-1), json(0), json(4294967296LL), json(-2147483649LL), json(18446744073709551615ULL), json(0.5)};
    const std::vector<json> reals{json(1e300)};
    int refused = 0;
    for (const auto& [path, pointer] : places) {
        if (!doc.at(pointer).is_number() || path == "version") continue;
        for (const json& value : doc.at(pointer).is_number_integer() ? integers : reals) {
            json changed = doc;
            changed.at(pointer) = value;
            const std::string message = loadMessage(changed);
            if (message.empty()) continue;
            ++refused;
            const std::string top = path.substr(0, path.find_first_of(".["));
            EXPECT_TRUE(message.find(top) != std::string::npos || message.find("synthesis model:") != std::string::npos)
                << path << " = " << value.dump() << ": " << message;
        }
    }
    EXPECT_GT(refused, 50);
}

TEST(ModelFile, OutOfRangeIndicesAndMismatchedSizesSayWhatAndWhere) {
    const json doc = json::parse(synthesisModelToJson(fittedModel()));
    const auto with = [&](const std::string& pointer, const json& value) {
        json changed = doc;
        changed.at(json::json_pointer(pointer)) = value;
        return loadMessage(changed);
    };
    const auto contains = [](const std::string& message, const std::string& part) {
        return message.find(part) != std::string::npos;
    };
    const int joints = static_cast<int>(doc["skeleton"]["joints"].size());
    EXPECT_PRED2(contains, with("/skeleton/joints/3/parent", 7),
                 "skeleton.joints[3].parent must be -1 or an earlier joint");
    EXPECT_PRED2(contains, with("/skeleton/joints/3/parent", -2), "skeleton.joints[3].parent is -2, outside -1..");
    EXPECT_PRED2(contains, with("/skeleton/endSites/0/parent", joints), "skeleton.endSites[0].parent is not a joint");
    EXPECT_PRED2(
        contains, with("/skeleton/translationJoint", joints),
        "skeleton.translationJoint is " + std::to_string(joints) + ", outside 0.." + std::to_string(joints - 1));
    EXPECT_PRED2(contains, with("/skeleton/joints/0/channels/0", "Wrotation"),
                 "skeleton.joints[0].channels has an unknown channel 'Wrotation'");
    EXPECT_PRED2(contains, with("/ground/feet/0/0/joint", joints), "foot point");
    EXPECT_PRED2(contains, with("/dofs/0/childJoint", joints), "invalid segment joints");
    EXPECT_PRED2(contains, with("/dofs/0/name", "elbow_l.flexion.twice"),
                 "dofs[0].name is an unknown degree of freedom");
    EXPECT_PRED2(contains, with("/sources/period", 4294967296LL), "sources.period is 4294967296, outside 2..");
    EXPECT_PRED2(contains, with("/sources/bandLimit", 1000000000), "sources.bandLimit is 1000000000, outside 0..");
    EXPECT_PRED2(contains, with("/preprocessing/harmonics", 0), "preprocessing.harmonics is 0, outside 1..100000");
    EXPECT_PRED2(contains, with("/perStyle/1/cycleSeconds", 0), "perStyle[1].cycleSeconds must be positive");
    json shorter = doc;
    shorter["perStyle"][2]["delays"].erase(0);
    const int features = static_cast<int>(doc["perStyle"][2]["delays"].size());
    EXPECT_PRED2(contains, loadMessage(shorter),
                 "perStyle[2].delays has " + std::to_string(features - 1) + " values, expected " +
                     std::to_string(features) + " (DoFs x sources)");
    json cut = doc;
    cut["perStyle"][0]["channelCycles"][4].erase(0);
    EXPECT_PRED2(contains, loadMessage(cut), "perStyle[0].channelCycles[4] has ");
    json odd = doc;
    for (json& row : odd["perStyle"][1]["flexionCalibration"]) row.erase(0);
    EXPECT_PRED2(contains, loadMessage(odd), "perStyle[1].flexionCalibration has rows of an odd length");
    json fewerRows = doc;
    fewerRows["perStyle"][1]["channelCycles"].erase(0);
    EXPECT_PRED2(contains, loadMessage(fewerRows), "perStyle[1].channelCycles is ");
    json effects = doc;
    effects["emotion"]["styleEffects"].erase(0);
    EXPECT_PRED2(contains, loadMessage(effects), "emotion.styleEffects has ");
    json source = doc;
    source["sources"]["coefficients"][1].push_back(0.0);
    EXPECT_PRED2(contains, loadMessage(source), "sources.coefficients[1] has ");
    json range = doc;
    range["jointRange"][5] = {0.0, 10.0, 0.0, 1.0, -10.0, 1.0};
    EXPECT_PRED2(contains, loadMessage(range),
                 "jointRange[5] must be [lowest x, y, z, highest x, y, z] with each lowest <= its highest");
    range["jointRange"].erase(0);
    EXPECT_PRED2(contains, loadMessage(range), "jointRange has ");
    // A number beyond double is malformed JSON, not an exception of the JSON library.
    std::string huge = doc.dump();
    huge.replace(huge.find("\"legLength\":") + 12, 1, "1e400,\"x\":");
    EXPECT_PRED2(contains, messageOf(huge), "m.json: error: not valid JSON");
}

TEST(ModelFile, AFileWithoutEveryOptionalFieldLoads) {
    // A version-1 file as the first writers made it: no ground contact, carrier, skeleton trial
    // count, stride option, recorded cycles' spread, recorded range or notes. It loads as a
    // root-carried, constant-speed model.
    json doc = json::parse(synthesisModelToJson(fittedModel()));
    doc.erase("ground");
    doc.erase("jointRange");
    doc.erase("notes");
    doc["skeleton"].erase("translationJoint");
    doc["skeleton"].erase("skeletonTrials");
    for (json& style : doc["perStyle"]) {
        style.erase("strideRange");
        style.erase("speedRange");
    }
    const SynthesisModel loaded = synthesisModelFromJson(doc.dump(), "old.json");
    EXPECT_FALSE(loaded.ground.available);
    EXPECT_EQ(loaded.translationJoint, 0);
    EXPECT_EQ(loaded.skeletonTrials, 0);
    EXPECT_TRUE(loaded.notes.empty());
    EXPECT_EQ(loaded.perStyle.size(), fittedModel().perStyle.size());
    EXPECT_TRUE(loaded.perStyle[1].channelCycles == fittedModel().perStyle[1].channelCycles);
    EXPECT_EQ(loaded.perStyle[1].strideRange[1], 0);  // unknown: the report takes the style's mean
    EXPECT_GT(fittedModel().perStyle[1].strideRange[0], 0);
    EXPECT_GT(fittedModel().perStyle[1].speedRange[1], fittedModel().perStyle[1].speedRange[0]);
    EXPECT_EQ(loaded.jointRange.rows(), 0);  // the report's range is then the styles' mean cycles'
    EXPECT_EQ(fittedModel().jointRange.rows(), static_cast<Eigen::Index>(fittedModel().skeleton.joints.size()));
}
