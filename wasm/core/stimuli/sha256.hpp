// SHA-256 (FIPS 180-4) of a byte string, as lower-case hex: the manifest's fingerprint of the model
// file and of every CSV, computed the same way in the native CLI and in the wasm build (no OpenSSL
// in the browser's module; the page may check it with crypto.subtle.digest).
#pragma once

#include <string>
#include <string_view>

namespace anechoic {

std::string sha256Hex(std::string_view bytes);

}  // namespace anechoic
