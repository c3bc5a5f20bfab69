// --labels PATTERN|FILE, shared by the subcommands that label files: a rule of gait/labels.hpp,
// or a label file (a path ending in .csv or .json) naming every file's style, actor and take.
#pragma once

#include "labels.hpp"

#include <string>
#include <vector>

namespace anechoic::cli {

struct LabelSource {
    std::string rule;  // when no label file is given
    std::string file;  // the label file's path
    LabelTable table;  // read from `file`
    bool fromFile() const { return !file.empty(); }
};

// Reads the label file or checks the rule; throws std::invalid_argument naming what is wrong
// (the rule's fault, or the label file's name and line).
LabelSource labelSource(const std::string& value);
// The same for a --labels argument: the problem is a UsageError (exit code 2, with the usage line).
LabelSource labelSourceArgument(const std::string& value);

// The label of each file. Throws std::invalid_argument when a label file's row names none of them.
std::vector<FileLabel> labelInputs(const LabelSource& source, const std::vector<std::string>& names);

}  // namespace anechoic::cli
