// What a call refuses with: the message of the std::invalid_argument it throws, or "accepted".
#pragma once

#include <stdexcept>
#include <string>

namespace anechoic::testing {

template <typename Call>
std::string refusalOf(const Call& call) {
    try {
        call();
    } catch (const std::invalid_argument& error) {
        return error.what();
    }
    return "accepted";
}

}  // namespace anechoic::testing
