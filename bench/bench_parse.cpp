// Native BVH parse speed on the Bandai walks: MB/s (10^6 bytes per second) of parseBvh over
// all files, the median of repeated passes. Prints one JSON line.
//   ./build/native/bench_parse [folder] [repeats]
#include "bvh.hpp"

#include <dirent.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace anechoic;

int main(int argc, char** argv) {
    const std::string folder = argc > 1 ? argv[1] : ANECHOIC_SHARED_DATA "/bandai-d1-walk";
    const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 21;
    std::vector<std::string> texts;
    if (DIR* dir = opendir(folder.c_str())) {
        while (const dirent* entry = readdir(dir)) {
            const std::string name = entry->d_name;
            if (name.size() < 4 || name.compare(name.size() - 4, 4, ".bvh") != 0) continue;
            std::ifstream in(folder + "/" + name, std::ios::binary);
            std::ostringstream text;
            text << in.rdbuf();
            texts.push_back(text.str());
        }
        closedir(dir);
    }
    if (texts.empty()) {
        std::fprintf(stderr, "bench_parse: no .bvh files in %s\n", folder.c_str());
        return 1;
    }
    std::size_t bytes = 0;
    for (const std::string& t : texts) bytes += t.size();

    std::vector<double> rates;
    std::size_t frames = 0;
    for (int r = 0; r < repeats; ++r) {
        frames = 0;
        const auto start = std::chrono::steady_clock::now();
        for (const std::string& t : texts) {
            const BvhParseResult result = parseBvh(t);
            if (!result.ok()) {
                std::fprintf(stderr, "bench_parse: a file failed to parse: %s\n",
                             result.diagnostics.back().toString().c_str());
                return 1;
            }
            frames += static_cast<std::size_t>(result.motion->frameCount);
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        rates.push_back(static_cast<double>(bytes) / 1e6 / seconds);
    }
    std::sort(rates.begin(), rates.end());
    std::printf(
        "{\"bench\":\"parse\",\"parser\":\"native\",\"files\":%zu,\"bytes\":%zu,\"frames\":%zu,\"repeats\":%d,"
        "\"mb_per_s_median\":%.1f,\"mb_per_s_min\":%.1f,\"mb_per_s_max\":%.1f}\n",
        texts.size(), bytes, frames, repeats, rates[rates.size() / 2], rates.front(), rates.back());
    return 0;
}
