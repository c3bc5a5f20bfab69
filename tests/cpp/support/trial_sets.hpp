// Sets of whole trials for the tests: demo-corpus walks generated as BVH text and parsed back
// (exactly as a user's files arrive), the Bandai walks of ../shared/data, and a quick seeded fit.
#pragma once

#include "analysis.hpp"
#include "bvh.hpp"
#include "demo_corpus.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace anechoic::testing {

// Parsed motions and the trial inputs that point into them.
struct ParsedTrials {
    std::vector<std::unique_ptr<Motion>> motions;
    std::vector<TrialInput> inputs;

    void add(const std::string& name, const std::string& text) {
        motions.push_back(std::make_unique<Motion>(readBvh(text, name)));
        TrialInput input;
        input.name = name;
        input.motion = motions.back().get();
        inputs.push_back(input);
    }
};

// actors x 5 styles x takes demo walks (only the neutral ones with onlyNeutral).
inline ParsedTrials demoTrials(int actors, int takes, bool onlyNeutral = false) {
    DemoCorpusOptions options;
    options.actors = actors;
    options.takes = takes;
    ParsedTrials out;
    for (const DemoTrialId& id : demoCorpusLayout(options)) {
        if (onlyNeutral && id.style != Emotion::Neutral) continue;
        const DemoFile file = generateDemoFile(options, id);
        out.add(file.name, file.text);
    }
    return out;
}

inline std::filesystem::path bandaiFolder() { return std::filesystem::path(ANECHOIC_SHARED_DATA) / "bandai-d1-walk"; }

// Every .bvh of bandaiFolder(), sorted by name, named by file name (empty when the folder is absent).
inline ParsedTrials bandaiTrials() {
    std::vector<std::filesystem::path> files;
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(bandaiFolder(), error))
        if (entry.path().extension() == ".bvh") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    ParsedTrials out;
    for (const auto& path : files) {
        std::ifstream in(path, std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        out.add(path.filename().string(), text.str());
    }
    return out;
}

// n = 3, positive weights, one start of 25 iterations, seed 11.
inline AnalysisOptions quickAnalysisOptions() {
    AnalysisOptions o;
    o.separation.sources = 3;
    o.separation.positive = true;
    o.separation.restarts = 1;
    o.separation.maxIterations = 25;
    o.separation.seed = 11;
    return o;
}

}  // namespace anechoic::testing
