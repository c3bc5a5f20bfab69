// The built-in demo corpus: synthetic emotional walking by simulated actors, written as
// real BVH files, so the app has data the moment it opens. No recorded data ships.
//
// Layout as in Omlor & Giese (2007): actors x 5 styles x takes, by default 13 x 5 x 3 =
// 195 files named "<actor>_<style>_<take>.bvh" (a01_angry_2.bvh). Every file depends only
// on (seed, actor, style, take), so one file can be made on its own and equals the same
// file of the whole corpus; the bytes are identical in the native and the wasm build.
// docs/demo-corpus.md lists every designed effect: it is the ground truth for users.
#pragma once

#include "gait_generator.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace anechoic {

enum class Emotion : int { Neutral, Happy, Angry, Sad, Fearful };
constexpr int kEmotionCount = 5;
const char* emotionName(Emotion emotion);  // "neutral", "happy", "angry", "sad", "fearful"

// A style relative to the same actor's neutral walk, at an actor's typical strength of
// expression (strength 1). With strength s a factor f becomes 1 + s (f - 1), an offset o s o.
struct EmotionEffect {
    double cadence = 1;                             // stride frequency
    double stanceShift = 0;                         // added to the stance fraction
    std::array<double, kGaitAngleCount> amplitude;  // factors on each angle's excursion, both sides
    std::array<double, kGaitAngleCount> offset;     // degrees added to each angle (posture)
};
const EmotionEffect& designedEmotionEffect(Emotion emotion);

// One simulated actor: body, own neutral gait and idiosyncrasies, expressiveness.
struct DemoActor {
    BodyProportions body;
    double cycleSeconds = 0;    // neutral stride time
    double stanceFraction = 0;  // neutral
    std::array<std::array<AngleShape, 2>, kGaitAngleCount> shapes{};
    std::array<double, kEmotionCount> strength{};  // how strongly this actor shows each style
};

// The defaults are the corpus the page and `anechoic demo` make unless told otherwise.
struct DemoCorpusOptions {
    std::uint64_t seed = 2007;
    int actors = 13;  // demoCorpusLimits()
    int takes = 3;
    int fps = 60;
};
// The options' ranges, the one copy that the CLI's parser and the page (the limits() binding) read;
// validateDemoOptions refuses others. File names hold two digits of actor and one of take.
struct DemoCorpusLimits {
    int minActors = 1, maxActors = 99;
    int minTakes = 1, maxTakes = 9;
    std::array<int, 2> fps = {{60, 120}};
};
constexpr DemoCorpusLimits demoCorpusLimits() { return {}; }
// Throws std::invalid_argument naming the bad option.
void validateDemoOptions(const DemoCorpusOptions& options);

struct DemoTrialId {
    int actor = 1;  // 1-based
    Emotion style = Emotion::Neutral;
    int take = 1;  // 1-based
};
std::string demoFileName(const DemoTrialId& id);
// Every trial of the corpus: actor by actor, style by style, take by take.
std::vector<DemoTrialId> demoCorpusLayout(const DemoCorpusOptions& options);

DemoActor demoActor(const DemoCorpusOptions& options, int actor);
// The full description of one walk: actor, style at this take's strength, variability.
GaitParameters demoGaitParameters(const DemoCorpusOptions& options, const DemoTrialId& id);
GeneratedWalk generateDemoWalk(const DemoCorpusOptions& options, const DemoTrialId& id);

struct DemoFile {
    std::string name;
    std::string text;  // BVH
};
// Digits in the BVH text: 0.001 cm at 1 m, 0.0001 deg at 10 deg; far below the noise.
constexpr int kDemoBvhPrecision = 6;
DemoFile generateDemoFile(const DemoCorpusOptions& options, const DemoTrialId& id);
std::vector<DemoFile> generateDemoCorpus(const DemoCorpusOptions& options);

}  // namespace anechoic
