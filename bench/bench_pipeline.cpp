// The whole pipeline natively (analysis.hpp), as `anechoic analyze` and the app run it: parse ->
// cycles -> X -> anechoic fit (n = 3, positivity) -> PCA -> emotion model (cross-validated), on
// the 30 Bandai walks (skipped when ../shared/data is absent) and on the 195-file demo corpus.
// Fixed work so native and wasm (bench/pipeline.mjs) do the same: one start, 20 iterations,
// tolerance 0, one thread. Median of repeated runs; one JSON line per corpus.
#include "analysis.hpp"
#include "bvh.hpp"
#include "demo_corpus.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace anechoic;
using Clock = std::chrono::steady_clock;

namespace {

struct File {
    std::string name, text;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}
double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

void measure(const char* corpus, const std::vector<File>& files, int repeats) {
    std::size_t bytes = 0;
    for (const File& f : files) bytes += f.text.size();
    std::map<std::string, std::vector<double>> times;
    AnalysisResult last;
    for (int r = 0; r <= repeats; ++r) {  // run 0 warms up
        const Clock::time_point start = Clock::now();
        std::vector<Motion> motions;
        motions.reserve(files.size());
        for (const File& f : files) motions.push_back(readBvh(f.text, f.name));
        std::vector<TrialInput> inputs;
        for (std::size_t i = 0; i < files.size(); ++i) {
            TrialInput input;
            input.name = files[i].name;
            input.motion = &motions[i];
            inputs.push_back(input);
        }
        AnalysisOptions o;
        o.separation.sources = 3;
        o.separation.positive = true;
        o.separation.restarts = 1;
        o.separation.maxIterations = 20;
        o.separation.tolerance = 0;
        o.separation.threads = 1;
        std::map<AnalysisStage, Clock::time_point> began;
        o.stage = [&](AnalysisStage s) { began[s] = Clock::now(); };
        const Clock::time_point parsed = Clock::now();
        last = analyse(inputs, o);
        const Clock::time_point done = Clock::now();
        if (r == 0) continue;
        const auto at = [&](AnalysisStage s) { return began.count(s) ? began[s] : done; };
        times["parse_ms"].push_back(ms(start, parsed));
        times["dataset_ms"].push_back(ms(parsed, at(AnalysisStage::Separation)));
        times["separation_ms"].push_back(ms(at(AnalysisStage::Separation), at(AnalysisStage::Comparison)));
        times["emotion_ms"].push_back(ms(at(AnalysisStage::EmotionModel), done));
        times["total_ms"].push_back(ms(start, done));
    }
    std::printf(
        "{\"bench\":\"pipeline\",\"build\":\"native\",\"corpus\":\"%s\",\"files\":%zu,\"bytes\":%zu,\"rows\":%ld,"
        "\"iterations\":%zu,\"repeats\":%d",
        corpus, files.size(), bytes, static_cast<long>(last.dataset.X.rows()), last.separation.history.size() - 1,
        repeats);
    for (const char* key : {"parse_ms", "dataset_ms", "separation_ms", "emotion_ms", "total_ms"})
        std::printf(",\"%s\":%.1f", key, median(times[key]));
    std::printf(",\"vaf\":%.5f,\"pcaVaf\":%.5f,\"emotionFitted\":%s}\n", last.separation.vaf, last.pcaVaf,
                last.emotionFitted ? "true" : "false");
    std::fflush(stdout);
}

}  // namespace

int main() {
    const std::filesystem::path folder = std::filesystem::path(ANECHOIC_SHARED_DATA) / "bandai-d1-walk";
    if (std::filesystem::exists(folder)) {
        std::vector<std::filesystem::path> paths;
        for (const auto& entry : std::filesystem::directory_iterator(folder))
            if (entry.path().extension() == ".bvh") paths.push_back(entry.path());
        std::sort(paths.begin(), paths.end());
        std::vector<File> files;
        for (const auto& path : paths) {
            std::ifstream in(path, std::ios::binary);
            std::ostringstream text;
            text << in.rdbuf();
            files.push_back({path.filename().string(), text.str()});
        }
        measure("bandai-30", files, 5);
    } else {
        std::fprintf(stderr, "bench_pipeline: skip bandai-30, shared data absent at %s\n", folder.string().c_str());
    }
    std::vector<File> demo;
    for (DemoFile& f : generateDemoCorpus({})) demo.push_back({f.name, std::move(f.text)});
    measure("demo-195", demo, 3);
    return 0;
}
