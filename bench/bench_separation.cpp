// Speed of the anechoic fit: the paper-scale problem (195 trials x 10 DoFs = 1,950 rows x 100
// samples, n = 3, positivity) with fixed restarts and iterations, then scaling in the row count.
// Prints one JSON line per measurement.
#include "anechoic_synthetic.hpp"
#include "separation.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

using namespace anechoic;

namespace {
double peakMegabytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss / 1024.0;  // Linux reports kilobytes
}

void measure(const char* name, int rows, int restarts, int iterations, int threads) {
    SyntheticMixtureOptions data;
    data.rows = rows;
    data.samples = 100;
    data.sources = 3;
    data.harmonics = 6;
    data.positive = true;
    data.maxDelay = 15;
    data.noise = 0.01;
    data.seed = 7;
    const SyntheticMixture m = makeSyntheticMixture(data);
    SeparationOptions o;
    o.sources = 3;
    o.positive = true;
    o.bandLimit = 12;
    o.maxDelay = 25;
    o.restarts = restarts;
    o.maxIterations = iterations;
    o.tolerance = 0;  // fixed work: run every iteration
    o.threads = threads;
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpuStart = std::clock();
    const SeparationResult fit = separate(m.X, o);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // CPU time of the process besides wall time: on a shared machine it shows the fit's own cost.
    const double cpuSeconds = static_cast<double>(std::clock() - cpuStart) / CLOCKS_PER_SEC;
    const std::size_t done = fit.history.size() - 1;
    std::printf(
        "{\"bench\":\"separation\",\"build\":\"native\",\"case\":\"%s\",\"rows\":%d,\"samples\":100,\"sources\":3,"
        "\"positive\":true,\"restarts\":%d,\"iterationsPerRestart\":%zu,\"threads\":%d,\"seconds\":%.4f,"
        "\"secondsPerIteration\":%.5f,\"cpuSeconds\":%.4f,\"vaf\":%.6f,\"peakRssMB\":%.1f}\n",
        name, rows, restarts, done, threads, seconds, seconds / (restarts * static_cast<double>(done)), cpuSeconds,
        fit.vaf, peakMegabytes());
    std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv) {
    const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
    measure("paper-scale", 1950, 2, 20, 1);
    measure("paper-scale", 1950, 2, 20, 2);
    for (int rows : {100, 1000, 5000, 20000}) {
        if (quick && rows > 5000) break;
        measure("scaling", rows, 1, 5, 1);
    }
    return 0;
}
