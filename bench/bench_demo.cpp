// Native demo-corpus speed: the 195 default walks generated as motions, then written as BVH
// text (writeBvh at the corpus precision), the median of repeated passes. Prints one JSON line.
//   ./build/native/bench_demo [repeats]
#include "bvh.hpp"
#include "demo_corpus.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace anechoic;

namespace {
double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}
double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

int main(int argc, char** argv) {
    const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
    const DemoCorpusOptions options;
    const std::vector<DemoTrialId> layout = demoCorpusLayout(options);
    std::vector<double> generateMs, textMs;
    std::size_t bytes = 0;
    for (int r = 0; r < repeats; ++r) {
        auto start = std::chrono::steady_clock::now();
        std::vector<Motion> motions;
        motions.reserve(layout.size());
        for (const DemoTrialId& id : layout) motions.push_back(generateDemoWalk(options, id).motion);
        generateMs.push_back(1e3 * secondsSince(start));
        start = std::chrono::steady_clock::now();
        bytes = 0;
        for (const Motion& m : motions) bytes += writeBvh(m, kDemoBvhPrecision).size();
        textMs.push_back(1e3 * secondsSince(start));
    }
    std::printf(
        "{\"bench\":\"demo_corpus\",\"build\":\"native\",\"files\":%zu,\"bytes\":%zu,\"repeats\":%d,"
        "\"generate_motions_ms\":%.1f,\"write_bvh_text_ms\":%.1f,\"text_mb_per_s\":%.1f}\n",
        layout.size(), bytes, repeats, median(generateMs), median(textMs), bytes / 1e3 / median(textMs));
    return 0;
}
