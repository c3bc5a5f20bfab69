// Seeded random numbers that are identical in the native and the wasm build: the standard
// distributions and std::log / std::cos are implementation-defined, so values come from the raw
// 64-bit draws and the portable log and cosine (portable_math.hpp).
#pragma once

#include <cstdint>
#include <random>

namespace anechoic {

class SeededRandom {
public:
    explicit SeededRandom(std::uint64_t seed) : engine_(mix(seed)) {}
    // Uniform in [0, 1) with 53 random bits.
    double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
    double uniform(double low, double high) { return low + (high - low) * uniform(); }
    // Standard normal by Box-Muller (one value per call, the partner discarded: simple and reproducible).
    double normal();
    std::uint64_t next() { return engine_(); }

    // SplitMix64 finaliser: decorrelates nearby seeds (seed, seed + 1, ... for restarts).
    static std::uint64_t mix(std::uint64_t x) {
        x += 0x9E3779B97F4A7C15ull;
        x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
        x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
        return x ^ (x >> 31);
    }

private:
    std::mt19937_64 engine_;
};

}  // namespace anechoic
