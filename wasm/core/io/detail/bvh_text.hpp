// Text helpers the BVH reader and writer share.
#pragma once

namespace anechoic {

// The C locale's whitespace (what std::isspace accepts), without the locale lookup.
inline bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

}  // namespace anechoic
