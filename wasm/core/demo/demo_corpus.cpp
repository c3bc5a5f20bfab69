#include "demo_corpus.hpp"

#include "bvh.hpp"
#include "portable_math.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace anechoic {
namespace {

using portable::mixSeed;
using portable::PortableRandom;

struct Change {
    int angle;
    double value;
};

EmotionEffect makeEffect(double cadence, double stanceShift, std::initializer_list<Change> amplitude,
                         std::initializer_list<Change> offset) {
    EmotionEffect e;
    e.cadence = cadence;
    e.stanceShift = stanceShift;
    e.amplitude.fill(1.0);
    e.offset.fill(0.0);
    for (const Change& c : amplitude) e.amplitude[c.angle] = c.value;
    for (const Change& c : offset) e.offset[c.angle] = c.value;
    return e;
}

// Directions from the perception literature (Montepare et al. 1987; Roether et al. 2009;
// Omlor & Giese 2007 for fear's smaller knee amplitude); sizes are this generator's
// choice. docs/demo-corpus.md shows the same table: keep them in step.
const EmotionEffect kEffects[kEmotionCount] = {
    makeEffect(1.0, 0.0, {}, {}),
    // Happy: faster, longer strides, much more arm swing, head up.
    makeEffect(1.08, -0.01,
               {{kHipFlexion, 1.12},
                {kKneeFlexion, 1.05},
                {kAnkleDorsiflexion, 1.10},
                {kShoulderFlexion, 1.45},
                {kElbowFlexion, 1.35},
                {kClavicleProtraction, 1.30},
                {kPelvisRotation, 1.20},
                {kThoraxRotation, 1.20}},
               {{kHeadFlexion, -3}, {kTrunkFlexion, -1.5}}),
    // Angry: fastest cadence, larger amplitudes nearly everywhere, flexed elbows, forward lean.
    makeEffect(1.10, -0.015,
               {{kHipFlexion, 1.15},
                {kKneeFlexion, 1.15},
                {kAnkleDorsiflexion, 1.12},
                {kShoulderFlexion, 1.50},
                {kElbowFlexion, 1.45},
                {kClavicleProtraction, 1.40},
                {kPelvisRotation, 1.25},
                {kThoraxRotation, 1.30},
                {kPelvisObliquity, 1.20}},
               {{kElbowFlexion, 12}, {kTrunkFlexion, 4}}),
    // Sad: slow, short strides, little arm swing, head and trunk bent forward, shoulders slumped.
    makeEffect(0.85, 0.025,
               {{kHipFlexion, 0.80},
                {kKneeFlexion, 0.88},
                {kAnkleDorsiflexion, 0.85},
                {kShoulderFlexion, 0.45},
                {kElbowFlexion, 0.50},
                {kClavicleProtraction, 0.50},
                {kPelvisRotation, 0.80},
                {kThoraxRotation, 0.70}},
               {{kHeadFlexion, 16},
                {kNeckFlexion, 6},
                {kTrunkFlexion, 7},
                {kClavicleProtraction, 5},
                {kClavicleElevation, -3},
                {kShoulderAbduction, -2}}),
    // Fearful: short strides, strongly reduced knee amplitude, arms held flexed and close, crouched.
    makeEffect(0.97, 0.02,
               {{kHipFlexion, 0.82},
                {kKneeFlexion, 0.70},
                {kAnkleDorsiflexion, 0.85},
                {kShoulderFlexion, 0.70},
                {kElbowFlexion, 0.75},
                {kPelvisRotation, 0.85}},
               {{kElbowFlexion, 18},
                {kKneeFlexion, 6},
                {kHipFlexion, 4},
                {kPelvisTilt, 4},
                {kTrunkFlexion, 5},
                {kHeadFlexion, 6},
                {kShoulderAbduction, -3},
                {kClavicleElevation, 3}}),
};

const char* const kEmotionNames[kEmotionCount] = {"neutral", "happy", "angry", "sad", "fearful"};

// Between-actor standard deviation of posture (degrees) per angle.
const double kPostureSd[kGaitAngleCount] = {2, 0.5, 1, 2.5, 0.8, 1, 2, 3, 2, 1.5, 4, 1.5, 2, 2, 2, 2, 3, 2.5, 6, 4};

double clamp(double x, double low, double high) { return std::max(low, std::min(high, x)); }

// Seeds of the independent streams: one per actor, one per (actor, style, take).
std::uint64_t actorSeed(const DemoCorpusOptions& o, int actor) {
    return mixSeed(o.seed, static_cast<std::uint64_t>(actor));
}
std::uint64_t takeSeed(const DemoCorpusOptions& o, const DemoTrialId& id) {
    return mixSeed(mixSeed(actorSeed(o, id.actor) ^ 0x5bd1e995ull, static_cast<std::uint64_t>(id.style)),
                   static_cast<std::uint64_t>(id.take));
}

}  // namespace

const char* emotionName(Emotion emotion) {
    const int i = static_cast<int>(emotion);
    if (i < 0 || i >= kEmotionCount) throw std::out_of_range("emotion " + std::to_string(i) + " does not exist");
    return kEmotionNames[i];
}

const EmotionEffect& designedEmotionEffect(Emotion emotion) {
    emotionName(emotion);  // range check
    return kEffects[static_cast<int>(emotion)];
}

void validateDemoOptions(const DemoCorpusOptions& o) {
    constexpr DemoCorpusLimits l = demoCorpusLimits();
    const auto range = [](int low, int high) { return std::to_string(low) + ".." + std::to_string(high); };
    if (o.actors < l.minActors || o.actors > l.maxActors)
        throw std::invalid_argument("demo corpus: actors must be " + range(l.minActors, l.maxActors) + ", not " +
                                    std::to_string(o.actors));
    if (o.takes < l.minTakes || o.takes > l.maxTakes)
        throw std::invalid_argument("demo corpus: takes must be " + range(l.minTakes, l.maxTakes) + ", not " +
                                    std::to_string(o.takes));
    if (o.fps != l.fps[0] && o.fps != l.fps[1])
        throw std::invalid_argument("demo corpus: fps must be " + std::to_string(l.fps[0]) + " or " +
                                    std::to_string(l.fps[1]) + ", not " + std::to_string(o.fps));
}

std::string demoFileName(const DemoTrialId& id) {
    constexpr DemoCorpusLimits l = demoCorpusLimits();
    if (id.actor < l.minActors || id.actor > l.maxActors || id.take < l.minTakes || id.take > l.maxTakes)
        throw std::invalid_argument("demo trial: actor must be " + std::to_string(l.minActors) + ".." +
                                    std::to_string(l.maxActors) + " and take " + std::to_string(l.minTakes) + ".." +
                                    std::to_string(l.maxTakes));
    char actor[8];
    std::snprintf(actor, sizeof actor, "a%02d", id.actor);
    return std::string(actor) + "_" + emotionName(id.style) + "_" + std::to_string(id.take) + ".bvh";
}

std::vector<DemoTrialId> demoCorpusLayout(const DemoCorpusOptions& o) {
    validateDemoOptions(o);
    std::vector<DemoTrialId> layout;
    for (int actor = 1; actor <= o.actors; ++actor)
        for (int style = 0; style < kEmotionCount; ++style)
            for (int take = 1; take <= o.takes; ++take) layout.push_back({actor, static_cast<Emotion>(style), take});
    return layout;
}

DemoActor demoActor(const DemoCorpusOptions& o, int actor) {
    validateDemoOptions(o);
    if (actor < 1 || actor > o.actors)
        throw std::invalid_argument("demo corpus: actor " + std::to_string(actor) + " is outside 1.." +
                                    std::to_string(o.actors));
    PortableRandom random(actorSeed(o, actor));
    DemoActor a;
    const double height = clamp(random.normal(171, 9), 152, 195);
    a.body = proportionsForHeight(height);
    for (double* segment : {&a.body.hipHalfWidth, &a.body.thigh, &a.body.shank, &a.body.ankleHeight,
                            &a.body.ankleToBall, &a.body.lumbar, &a.body.thorax, &a.body.chestToNeck, &a.body.neck,
                            &a.body.head, &a.body.clavicle, &a.body.upperArm, &a.body.forearm, &a.body.hand})
        *segment *= clamp(random.normal(1, 0.025), 0.93, 1.07);
    // Taller people take longer strides at a lower cadence.
    a.cycleSeconds = clamp(1.08 * std::sqrt(height / 171) * random.normal(1, 0.05), 0.9, 1.35);
    a.stanceFraction = clamp(random.normal(0.60, 0.008), 0.58, 0.62);
    for (int angle = 0; angle < kGaitAngleCount; ++angle) {
        const double amplitude = clamp(random.normal(1, angle == kKneeFlexion ? 0.05 : 0.08), 0.8, 1.2);
        double offset = random.normal(0, angle == kKneeFlexion ? 1.5 : kPostureSd[angle]);
        // A walker's hip-flexion posture comes with the pelvis tilted the same way, so the
        // thighs keep their angles in the world and both feet still reach the ground.
        if (angle == kHipFlexion) offset = a.shapes[kPelvisTilt][kRight].offset + random.normal(0, 0.5);
        AngleShape common;
        for (int k = 0; k < kGaitHarmonics; ++k) {
            common.harmonicGain[k] = clamp(random.normal(1, k == 0 ? 0.04 : 0.10), 0.7, 1.3);
            common.harmonicShift[k] = random.normal(0, 0.05);
        }
        for (int side : {kRight, kLeft}) {
            AngleShape& shape = a.shapes[angle][side];
            shape = common;
            // A little left-right asymmetry, as in every real walker.
            shape.amplitude = amplitude * clamp(random.normal(1, 0.03), 0.9, 1.1);
            shape.offset = offset + random.normal(0, 0.15 * kPostureSd[angle]);
        }
    }
    a.strength[0] = 0;
    for (int style = 1; style < kEmotionCount; ++style) a.strength[style] = clamp(random.normal(1, 0.25), 0.5, 1.6);
    return a;
}

GaitParameters demoGaitParameters(const DemoCorpusOptions& o, const DemoTrialId& id) {
    const DemoActor actor = demoActor(o, id.actor);
    if (id.take < 1 || id.take > o.takes)
        throw std::invalid_argument("demo corpus: take " + std::to_string(id.take) + " is outside 1.." +
                                    std::to_string(o.takes));
    const EmotionEffect& effect = designedEmotionEffect(id.style);
    PortableRandom random(takeSeed(o, id));
    const double strength = actor.strength[static_cast<int>(id.style)] * clamp(random.normal(1, 0.08), 0.8, 1.2);
    auto scaled = [&](double factor) { return std::max(0.1, 1 + strength * (factor - 1)); };

    GaitParameters p;
    p.body = actor.body;
    p.fps = o.fps;
    p.cycleSeconds = actor.cycleSeconds / scaled(effect.cadence) * clamp(random.normal(1, 0.02), 0.95, 1.05);
    p.stanceFraction = clamp(actor.stanceFraction + strength * effect.stanceShift, 0.57, 0.66);
    p.startPhase = random.uniform();
    p.startCycles = random.uniform(0.6, 0.9);
    p.steadyCycles = 3;
    p.stopCycles = random.uniform(0.6, 0.9);
    const double takeAmplitude = clamp(random.normal(1, 0.03), 0.92, 1.08);
    p.shapes = actor.shapes;
    for (int angle = 0; angle < kGaitAngleCount; ++angle) {
        const double posture = random.normal(0, 0.2 * kPostureSd[angle]);
        for (int side : {kRight, kLeft}) {
            AngleShape& shape = p.shapes[angle][side];
            shape.amplitude *= scaled(effect.amplitude[angle]) * takeAmplitude;
            shape.offset += strength * effect.offset[angle] + posture;
        }
    }
    p.seed = mixSeed(takeSeed(o, id), 7);
    return p;
}

GeneratedWalk generateDemoWalk(const DemoCorpusOptions& o, const DemoTrialId& id) {
    return generateWalk(demoGaitParameters(o, id));
}

DemoFile generateDemoFile(const DemoCorpusOptions& o, const DemoTrialId& id) {
    return {demoFileName(id), writeBvh(generateDemoWalk(o, id).motion, kDemoBvhPrecision)};
}

std::vector<DemoFile> generateDemoCorpus(const DemoCorpusOptions& o) {
    std::vector<DemoFile> files;
    for (const DemoTrialId& id : demoCorpusLayout(o)) files.push_back(generateDemoFile(o, id));
    return files;
}

}  // namespace anechoic
