// Native speed of turning all Bandai walks into X (paper DoFs, N = 100, middle cycle), after
// parsing; and of the whole path from BVH text. Median of repeated passes. One JSON line each.
//   ./build/native/bench_dataset [folder] [repeats]
#include "bvh.hpp"
#include "dataset.hpp"

#include <dirent.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace anechoic;

namespace {
double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
    const std::string folder = argc > 1 ? argv[1] : ANECHOIC_SHARED_DATA "/bandai-d1-walk";
    const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 11;
    std::vector<std::string> names, texts;
    if (DIR* dir = opendir(folder.c_str())) {
        while (const dirent* entry = readdir(dir)) {
            const std::string name = entry->d_name;
            if (name.size() < 4 || name.compare(name.size() - 4, 4, ".bvh") != 0) continue;
            std::ifstream in(folder + "/" + name, std::ios::binary);
            std::ostringstream text;
            text << in.rdbuf();
            names.push_back(name);
            texts.push_back(text.str());
        }
        closedir(dir);
    }
    if (texts.empty()) {
        std::fprintf(stderr, "bench_dataset: skip, no .bvh files in %s\n", folder.c_str());
        return 0;
    }
    using Clock = std::chrono::steady_clock;
    std::vector<double> buildSeconds, totalSeconds;
    long rows = 0;
    for (int r = 0; r < repeats; ++r) {
        const auto start = Clock::now();
        std::vector<Motion> motions;
        for (std::size_t i = 0; i < texts.size(); ++i) motions.push_back(readBvh(texts[i], names[i]));
        const auto parsed = Clock::now();
        std::vector<TrialInput> inputs;
        for (std::size_t i = 0; i < motions.size(); ++i) inputs.push_back({names[i], &motions[i], std::nullopt});
        const Dataset d = buildDataset(inputs);
        const auto done = Clock::now();
        rows = static_cast<long>(d.X.rows());
        buildSeconds.push_back(std::chrono::duration<double>(done - parsed).count());
        totalSeconds.push_back(std::chrono::duration<double>(done - start).count());
    }
    std::printf(
        "{\"bench\": \"dataset\", \"runtime\": \"native\", \"files\": %zu, \"rows\": %ld, \"cols\": 100, "
        "\"build_ms\": %.1f, \"parse_and_build_ms\": %.1f, \"repeats\": %d}\n",
        texts.size(), rows, 1e3 * median(buildSeconds), 1e3 * median(totalSeconds), repeats);
    return 0;
}
