// The Fig. 1 sweep's refits (issue #18 item 3) on the demo corpus: the full sweep (PCA, FastICA,
// anechoic, anechoic positive, n = 1..8) with the CLI's default fit options, one thread, for
// each way of refitting: cold restarts as before, stop on a plateau, warm start n + 1 from n,
// both. One JSON line per cell (VAF, CPU seconds) and one per variant (totals, largest VAF gap
// to the cold curve). CPU time per cell from the progress callback's "cell done" events (one
// thread, so the cells finish one after the other).
//   bench_sweep [actors] [variants] [restarts iterations]
//     actors: 15 walks each (default 1); variants: any of c (cold), p (plateau), w (warm, the
//     default), b (both), default "cw"; restarts and iterations of each fit: default 3 and 100 (the
//     CLI's), the page's Fig. 1 uses 1 and 30 (web/sweep-pool.js sweepOptions; bench/first-use.mjs
//     runs `bench_sweep 13 w 1 30` as the native side of the browser's sweep).
// (npm run bench runs the defaults, about 80 s of CPU).
#include "analysis.hpp"
#include "baselines.hpp"
#include "bvh.hpp"
#include "demo_corpus.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

using namespace anechoic;

namespace {

double cpuNow() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// X of the demo corpus as `anechoic analyze` builds it (default dataset options).
Eigen::MatrixXd demoMatrix(int actors) {
    DemoCorpusOptions demo;
    demo.actors = actors;
    std::vector<Motion> motions;
    std::vector<std::string> names;
    for (const DemoFile& f : generateDemoCorpus(demo)) {
        motions.push_back(readBvh(f.text, f.name));
        names.push_back(f.name);
    }
    std::vector<TrialInput> inputs;
    for (std::size_t i = 0; i < motions.size(); ++i) {
        TrialInput input;
        input.name = names[i];
        input.motion = &motions[i];
        inputs.push_back(input);
    }
    AnalysisOptions o;
    o.fitEmotions = false;
    o.separation.restarts = 1;
    o.separation.maxIterations = 0;  // only the dataset is wanted
    return analyse(inputs, o).dataset.X;
}

struct Variant {
    char key;
    const char* name;
    bool plateau, warm;
};

}  // namespace

int main(int argc, char** argv) {
    const int actors = std::clamp(argc > 1 ? std::atoi(argv[1]) : 1, 1, demoCorpusLimits().maxActors);
    const std::string keys = argc > 2 ? argv[2] : "cw";
    const int restarts = argc > 3 ? std::max(1, std::atoi(argv[3])) : SeparationOptions{}.restarts;
    const int iterations = argc > 4 ? std::max(1, std::atoi(argv[4])) : SeparationOptions{}.maxIterations;
    const Eigen::MatrixXd X = demoMatrix(actors);
    std::vector<std::vector<double>> cold;  // [method][n - 1] of the cold variant, when run
    for (const Variant& v : {Variant{'c', "cold", false, false}, Variant{'p', "plateau", true, false},
                             Variant{'w', "warm", false, true}, Variant{'b', "plateau+warm", true, true}}) {
        if (keys.find(v.key) == std::string::npos) continue;
        SweepOptions o;  // the CLI's defaults: 3 restarts, 100 iterations
        o.stopOnPlateau = v.plateau;
        o.warmStart = v.warm;
        o.separation.threads = 1;
        o.separation.restarts = restarts;
        o.separation.maxIterations = iterations;
        std::vector<std::vector<double>> seconds(o.methods.size(), std::vector<double>(o.maxSources, 0.0));
        double last = cpuNow();
        o.progress = [&](const SweepProgress& p) {
            if (p.iteration >= 0) return true;
            const double now = cpuNow();
            const auto m = std::find(o.methods.begin(), o.methods.end(), p.method) - o.methods.begin();
            seconds[m][p.sources - 1] = now - last;
            last = now;
            return true;
        };
        const double started = cpuNow();
        const auto wallStarted = std::chrono::steady_clock::now();
        const SweepResult r = baselineSweep(X, o);
        const double total = cpuNow() - started;
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStarted).count();
        double gap = 0, refits = 0;
        bool monotone = true;
        for (std::size_t m = 0; m < r.methods.size(); ++m)
            for (std::size_t c = 0; c < r.sources.size(); ++c) {
                const double vaf = r.vaf[m][c];
                if (c > 0 && vaf < r.vaf[m][c - 1]) monotone = false;
                const bool fitted =
                    r.methods[m] == BaselineMethod::Anechoic || r.methods[m] == BaselineMethod::AnechoicPositive;
                if (fitted) refits += seconds[m][c];
                const double coldVaf = cold.empty() ? vaf : cold[m][c];
                if (fitted) gap = std::max(gap, coldVaf - vaf);
                std::printf(
                    "{\"bench\":\"sweep_cell\",\"build\":\"native\",\"variant\":\"%s\",\"rows\":%ld,\"method\":\"%s\","
                    "\"n\":%d,\"vaf\":%.6f,\"vaf_minus_cold\":%.6f,\"cpu_seconds\":%.3f}\n",
                    v.name, static_cast<long>(X.rows()), baselineMethodName(r.methods[m]), r.sources[c], vaf,
                    vaf - coldVaf, seconds[m][c]);
            }
        if (v.key == 'c') cold = r.vaf;
        std::printf(
            "{\"bench\":\"sweep_refits\",\"build\":\"native\",\"variant\":\"%s\",\"files\":%d,\"rows\":%ld,\"threads\":1,"
            "\"restarts\":%d,\"iterations\":%d,\"seconds\":%.2f,\"cpu_seconds\":%.2f,\"anechoic_cpu_seconds\":%.2f,\"largest_vaf_below_cold\":%.6f,\"monotone\":%s}\n",
            v.name, actors * 15, static_cast<long>(X.rows()), restarts, iterations, wall, total, refits,
            cold.empty() ? 0.0 : gap, monotone ? "true" : "false");
        std::fflush(stdout);
    }
    return 0;
}
