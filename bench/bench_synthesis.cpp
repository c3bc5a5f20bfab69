// Cost of one full-body pose of the synthesis (target <= 20 µs native), of blending a new slider
// vector (also with the stance feet locked), of the viewer's one-cycle point call (also locked:
// the blend included, as the viewer pays it per slider move), of that cycle
// with its plausibility report (what the page calls per slider move) and of the report of a saved
// walk, on a model of the demo corpus (5 actors x 5 styles x 2 takes, n = 3, positive). One JSON
// line per measurement.
#include "analysis.hpp"
#include "bvh.hpp"
#include "demo_corpus.hpp"
#include "plausibility.hpp"
#include "synthesis.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>

using namespace anechoic;
using Clock = std::chrono::steady_clock;

namespace {
// Wall time per call (µs); the process CPU time per call goes to *cpu (the machine may be shared:
// wall time then counts the other processes' turns too).
template <typename F>
double microsecondsPerCall(int calls, F&& f, double* cpu = nullptr) {
    const std::clock_t cpuStart = std::clock();
    const auto start = Clock::now();
    for (int i = 0; i < calls; ++i) f(i);
    const double wall = std::chrono::duration<double, std::micro>(Clock::now() - start).count() / calls;
    if (cpu) *cpu = 1e6 * static_cast<double>(std::clock() - cpuStart) / CLOCKS_PER_SEC / calls;
    return wall;
}

// `, "<name>": value` for the JSON lines; nothing in the wasm build, whose clock() is wall time.
std::string cpuField(const char* name, double value) {
#ifdef __EMSCRIPTEN__
    (void)name;
    (void)value;
    return "";
#else
    char text[80];
    std::snprintf(text, sizeof text, ", \"%s\": %.3f", name, value);
    return text;
#endif
}
}  // namespace

int main() {
    DemoCorpusOptions corpus;
    corpus.actors = 5;
    corpus.takes = 2;
    std::vector<std::unique_ptr<Motion>> motions;
    std::vector<TrialInput> inputs;
    for (const DemoTrialId& id : demoCorpusLayout(corpus)) {
        const DemoFile file = generateDemoFile(corpus, id);
        motions.push_back(std::make_unique<Motion>(readBvh(file.text, file.name)));
        inputs.push_back(TrialInput{file.name, motions.back().get(), std::nullopt, std::nullopt});
    }
    AnalysisOptions options;
    options.separation.positive = true;
    options.separation.restarts = 1;
    options.separation.maxIterations = 30;
    const auto buildStart = Clock::now();
    const AnalysisResult analysis = analyse(inputs, options);
    const double analysisSeconds = std::chrono::duration<double>(Clock::now() - buildStart).count();
    const auto modelStart = Clock::now();
    SynthesisModel built = buildSynthesisModel(analysis, inputs);
    const double modelSeconds = std::chrono::duration<double>(Clock::now() - modelStart).count();
    built.ground.lockFeet = false;  // the free-feet rows; the locked ones (the default) below
    const Synthesizer synthesizer(std::move(built));
    const SynthesisModel& m = synthesizer.model();
    Eigen::VectorXd e = Eigen::VectorXd::Zero(m.styleCount());
    e[1] = 1.2;
    e[2] = -0.4;
    const BlendedStyle blended = synthesizer.blend(e);
    std::vector<double> channels(m.channelCount());
    double sink = 0;
    const int poses = 200000;
    // A slightly different slider vector per call, so that no call repeats the previous one's work.
    const auto nudged = [&e](int i) {
        Eigen::VectorXd v = e;
        v[0] = 0.001 * i;
        return v;
    };
    double poseCpu = 0, blendCpu = 0, cycleCpu = 0, lockedBlendCpu = 0, lockedPoseCpu = 0, lockedCycleCpu = 0;
    const double pose = microsecondsPerCall(
        poses,
        [&](int i) {
            synthesizer.pose(blended, i * 0.00731, channels.data());
            sink += channels[3];
        },
        &poseCpu);
    const double blend = microsecondsPerCall(
        200, [&](int i) { sink += synthesizer.blend(nudged(i)).cycleSeconds; }, &blendCpu);
    const double cycle = microsecondsPerCall(
        100, [&](int i) { sink += synthesizer.pointPositions(nudged(i), 60)[5]; }, &cycleCpu);
    const double reported =
        microsecondsPerCall(30, [&](int i) { sink += reportedCycle(synthesizer, nudged(i), 90).points[5]; });
    const Motion walk = synthesizer.motion(e, 4, 60);
    const double report =
        microsecondsPerCall(30, [&](int) { sink += plausibilityReport(synthesizer, e, walk).stride; });
    SynthesisModel lockedModel = m;
    lockedModel.ground.lockFeet = true;
    const Synthesizer locked(lockedModel);
    const double lockedBlend = microsecondsPerCall(
        50, [&](int i) { sink += locked.blend(nudged(i)).cycleSeconds; }, &lockedBlendCpu);
    const double lockedCycle = microsecondsPerCall(
        30, [&](int i) { sink += locked.pointPositions(nudged(i), 60)[5]; }, &lockedCycleCpu);
    const BlendedStyle lockedStyle = locked.blend(e);
    const double lockedPose = microsecondsPerCall(
        50000,
        [&](int i) {
            locked.pose(lockedStyle, i * 0.00731, channels.data());
            sink += channels[3];
        },
        &lockedPoseCpu);
    std::printf(
        "{\"bench\": \"synthesis\", \"what\": \"build model\", \"trials\": %zu, \"analysisSeconds\": %.3f, \"modelSeconds\": %.3f}\n",
        inputs.size(), analysisSeconds, modelSeconds);
    std::printf(
        "{\"bench\": \"synthesis\", \"what\": \"one full-body pose\", \"channels\": %d, \"modelledDofs\": %zu, \"microseconds\": %.3f%s}\n",
        m.channelCount(), m.dofs.size(), pose, cpuField("cpuMicroseconds", poseCpu).c_str());
    std::printf("{\"bench\": \"synthesis\", \"what\": \"blend a new style vector\", \"microseconds\": %.3f%s}\n", blend,
                cpuField("cpuMicroseconds", blendCpu).c_str());
    std::printf(
        "{\"bench\": \"synthesis\", \"what\": \"pointPositions, 60 frames per cycle\", \"microseconds\": %.3f, \"microsecondsPerFrame\": %.3f%s}\n",
        cycle, cycle / 60, cpuField("cpuMicrosecondsPerFrame", cycleCpu / 60).c_str());
    std::printf(
        "{\"bench\": \"synthesis\", \"what\": \"reportedCycle (viewer cycle + plausibility), 90 frames per cycle\", \"microseconds\": %.3f, \"microsecondsPerFrame\": %.3f}\n",
        reported, reported / 90);
    std::printf(
        "{\"bench\": \"synthesis\", \"what\": \"plausibility report of a saved walk\", \"frames\": %d, \"microseconds\": %.3f}\n",
        walk.frameCount, report);
    std::printf(
        "{\"bench\": \"synthesis\", \"what\": \"blend a new style vector, feet locked\", \"microseconds\": %.3f%s}\n",
        lockedBlend, cpuField("cpuMicroseconds", lockedBlendCpu).c_str());
    std::printf("{\"bench\": \"synthesis\", \"what\": \"one full-body pose, feet locked\", \"microseconds\": %.3f%s}\n",
                lockedPose, cpuField("cpuMicroseconds", lockedPoseCpu).c_str());
    std::printf(
        "{\"bench\": \"synthesis\", \"what\": \"pointPositions, 60 frames per cycle, feet locked\", \"microseconds\": %.3f, \"microsecondsPerFrame\": %.3f%s}\n",
        lockedCycle, lockedCycle / 60, cpuField("cpuMicrosecondsPerFrame", lockedCycleCpu / 60).c_str());
    std::fprintf(stderr, "(checksum %g)\n", sink);
    return 0;
}
