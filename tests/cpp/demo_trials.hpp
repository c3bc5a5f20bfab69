// Demo-corpus walks for the tests that need whole trials: generated as BVH text and parsed back,
// exactly as a user's files arrive, plus a quick seeded fit of them.
#pragma once

#include "analysis.hpp"
#include "bvh.hpp"
#include "demo_corpus.hpp"

#include <memory>
#include <vector>

namespace anechoic::testing {

// Parsed motions and the trial inputs that point into them.
struct ParsedTrials {
    std::vector<std::unique_ptr<Motion>> motions;  // owned here; inputs point into them
    std::vector<TrialInput> inputs;
};

inline ParsedTrials demoTrials(int actors, int takes) {
    ParsedTrials out;
    DemoCorpusOptions options;
    options.actors = actors;
    options.takes = takes;
    for (const DemoTrialId& id : demoCorpusLayout(options)) {
        const DemoFile file = generateDemoFile(options, id);
        out.motions.push_back(std::make_unique<Motion>(readBvh(file.text, file.name)));
        TrialInput input;
        input.name = file.name;
        input.motion = out.motions.back().get();
        out.inputs.push_back(input);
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
