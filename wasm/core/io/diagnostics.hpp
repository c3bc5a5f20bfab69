// Problems found in user input, located by file, line and column.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace anechoic {

enum class Severity { Warning, Error };

struct Diagnostic {
    Severity severity = Severity::Error;
    std::string file;
    int line = 0;    // 1-based; 0 when the problem has no single place
    int column = 0;  // 1-based
    std::string message;

    // "walk.bvh:12:5: error: ..." — the form compilers use, so editors can jump to it.
    std::string toString() const;
};

// Thrown when input cannot be used at all; carries the located diagnostic.
class InputError : public std::runtime_error {
public:
    explicit InputError(Diagnostic diagnostic);
    const Diagnostic& diagnostic() const { return diagnostic_; }

private:
    Diagnostic diagnostic_;
};

}  // namespace anechoic
