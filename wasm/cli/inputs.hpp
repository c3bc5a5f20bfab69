// The files a subcommand reads: paths, folders (every .bvh below, sorted), glob patterns (for
// shells that pass them through, or quoted ones), and "-" for standard input.
#pragma once

#include <string>
#include <vector>

namespace anechoic::cli {

struct InputFile {
    std::string name;  // as shown in messages: the path, or "<stdin>"
    std::string text;
    std::string error;  // why it could not be read (then text is empty)
};

// In argument order; a folder expands to its .bvh files (any case, recursively, sorted), a
// pattern with * ? [ to its matches (sorted). A folder without .bvh files or a pattern without
// matches gives one entry with an error, so the caller reports it and goes on.
std::vector<InputFile> collectInputs(const std::vector<std::string>& arguments);

}  // namespace anechoic::cli
