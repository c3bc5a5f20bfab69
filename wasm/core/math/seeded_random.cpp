#include "seeded_random.hpp"

#include <cmath>

namespace anechoic {

double SeededRandom::normal() {
    const double u1 = 1.0 - uniform();  // in (0, 1], so the log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586476925 * u2);
}

}  // namespace anechoic
