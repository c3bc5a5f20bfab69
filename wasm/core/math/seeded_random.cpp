#include "seeded_random.hpp"

#include "portable_math.hpp"

#include <cmath>

namespace anechoic {

double SeededRandom::normal() {
    const double u1 = 1.0 - uniform();  // in (0, 1], so the log is finite
    const double u2 = uniform();
    // The portable log and cosine (std::log and std::cos differ between glibc and musl).
    return std::sqrt(-2.0 * portable::portableLog(u1)) * portable::portableCos(2.0 * portable::kPi * u2);
}

}  // namespace anechoic
