#include "inputs.hpp"

#include "command.hpp"

#include <glob.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace anechoic::cli {
namespace {

bool isBvh(const std::filesystem::path& path) {
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return extension == ".bvh";
}

InputFile readOne(const std::string& path) {
    InputFile file;
    file.name = path == "-" ? "<stdin>" : path;
    std::error_code error;
    if (path != "-" && std::filesystem::is_directory(path, error)) {
        file.error = "is a folder";
        return file;
    }
    if (!readInput(path, file.text)) file.error = "cannot read the file";
    return file;
}

}  // namespace

std::vector<InputFile> collectInputs(const std::vector<std::string>& arguments) {
    std::vector<InputFile> files;
    for (const std::string& argument : arguments) {
        std::error_code error;
        if (argument != "-" && std::filesystem::is_directory(argument, error)) {
            std::vector<std::string> found;
            for (auto it = std::filesystem::recursive_directory_iterator(argument, error);
                 !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error))
                if (it->is_regular_file(error) && isBvh(it->path())) found.push_back(it->path().string());
            std::sort(found.begin(), found.end());
            if (found.empty()) files.push_back({argument, "", "no .bvh files in this folder"});
            for (const std::string& path : found) files.push_back(readOne(path));
        } else if (argument != "-" && !std::filesystem::exists(argument, error) &&
                   argument.find_first_of("*?[") != std::string::npos) {
            glob_t matches{};
            const int status = glob(argument.c_str(), 0, nullptr, &matches);
            std::vector<std::string> found;
            if (status == 0)
                for (std::size_t i = 0; i < matches.gl_pathc; ++i) found.push_back(matches.gl_pathv[i]);
            globfree(&matches);
            std::sort(found.begin(), found.end());
            if (found.empty()) files.push_back({argument, "", "no file matches this pattern"});
            for (const std::string& path : found) files.push_back(readOne(path));
        } else {
            files.push_back(readOne(argument));
        }
    }
    return files;
}

}  // namespace anechoic::cli
