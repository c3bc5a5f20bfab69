#include "labels_option.hpp"

#include "command.hpp"
#include "options.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace anechoic::cli {
namespace {

bool endsWith(std::string text, const std::string& tail) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
    return text.size() >= tail.size() && text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

LabelSource labelSource(const std::string& value) {
    LabelSource source;
    if (endsWith(value, ".csv") || endsWith(value, ".json")) {
        std::string text;
        if (!readInput(value, text)) throw std::invalid_argument("label file " + value + ": cannot read the file");
        source.file = value;
        source.table = readLabelTable(text, value);
    } else {
        source.rule = value;
        parseLabelRule(value);
    }
    return source;
}

LabelSource labelSourceArgument(const std::string& value) {
    try {
        return labelSource(value);
    } catch (const std::invalid_argument& error) {
        throw UsageError(error.what());
    }
}

std::vector<FileLabel> labelInputs(const LabelSource& source, const std::vector<std::string>& names) {
    return source.fromFile() ? labelFilesFromTable(names, source.table) : labelFiles(names, source.rule);
}

}  // namespace anechoic::cli
