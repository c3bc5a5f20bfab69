// Checked reading of JSON documents (nlohmann::json) for every stage's serialisation: a value of
// the wrong type, a missing field, an integer out of range or an array of the wrong size is a
// FieldError naming where it is ("sources.coefficients[2][5] is not a number"), never an
// exception of the JSON library and never a silent truncation.
//
// A type's from_json(const json&, T&) (found by nlohmann through ADL) reports paths relative to
// its own value; read<T>(value, where) puts them below `where`, so nested readers compose.
#pragma once

#include "diagnostics.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <climits>
#include <stdexcept>
#include <string>
#include <vector>

namespace anechoic::json_read {

using nlohmann::json;

class FieldError : public std::runtime_error {
public:
    // `path`: "" for the value itself (shown as "the document"), "period", "rows[2]", ...
    FieldError(std::string path, std::string problem);
    const std::string& path() const { return path_; }
    const std::string& problem() const { return problem_; }
    // The same problem seen from `parent`: "coefficients[2]" within "sources" is "sources.coefficients[2]".
    FieldError within(const std::string& parent) const;

private:
    std::string path_, problem_;
};

// "a" + "b" = "a.b", "a" + "[2]" = "a[2]", "" + "b" = "b".
std::string joinPath(const std::string& parent, const std::string& child);
std::string indexPath(const std::string& parent, std::size_t index);

const json& field(const json& object, const char* name, const std::string& where);
bool hasField(const json& object, const char* name);
double number(const json& value, const std::string& where);
int integer(const json& value, const std::string& where, long long low = INT_MIN, long long high = INT_MAX);
bool flag(const json& value, const std::string& where);
std::string text(const json& value, const std::string& where);
std::vector<std::string> strings(const json& value, const std::string& where);
// size < 0: any length.
Eigen::VectorXd vector(const json& value, const std::string& where, Eigen::Index size = -1);
// An array of `rows` arrays of `cols` numbers (cols < 0: any, the same in every row).
Eigen::MatrixXd matrix(const json& value, const std::string& where, Eigen::Index rows, Eigen::Index cols);
// Rows of interleaved [re, im, re, im, ...] pairs: rows x cols complex values (cols < 0: any).
Eigen::MatrixXcd complexRows(const json& value, const std::string& where, Eigen::Index rows, Eigen::Index cols);

json vectorJson(const Eigen::VectorXd& v);
json matrixJson(const Eigen::MatrixXd& m);  // an array of rows
json complexRowsJson(const Eigen::MatrixXcd& m);

// value.get<T>() (T's from_json), its FieldErrors placed below `where`.
template <class T>
T read(const json& value, const std::string& where) {
    try {
        return value.get<T>();
    } catch (const FieldError& error) {
        throw error.within(where);
    }
}

// An array of T, each element read as above (T's FieldErrors below "where[i]").
template <class T>
std::vector<T> readArray(const json& value, const std::string& where) {
    if (!value.is_array()) throw FieldError(where, "is not an array");
    std::vector<T> out;
    for (std::size_t i = 0; i < value.size(); ++i) out.push_back(read<T>(value[i], indexPath(where, i)));
    return out;
}

// Parses a whole document; malformed JSON (and numbers beyond double) is an InputError naming
// `fileName` with the line and column of the problem.
json parseDocument(const std::string& text, const std::string& fileName);

}  // namespace anechoic::json_read
