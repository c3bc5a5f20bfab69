#include "json_read.hpp"

#include <algorithm>
#include <complex>

namespace anechoic::json_read {
namespace {

std::string shown(const std::string& path) { return path.empty() ? "the document" : path; }

// 1-based line and column of a byte offset.
void lineAndColumn(const std::string& text, std::size_t offset, int& line, int& column) {
    line = 1;
    column = 1;
    for (std::size_t i = 0; i < std::min(offset, text.size()); ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
}

const json& array(const json& value, const std::string& where) {
    if (!value.is_array()) throw FieldError(where, "is not an array");
    return value;
}

}  // namespace

FieldError::FieldError(std::string path, std::string problem)
    : std::runtime_error(shown(path) + " " + problem), path_(std::move(path)), problem_(std::move(problem)) {}

FieldError FieldError::within(const std::string& parent) const { return FieldError(joinPath(parent, path_), problem_); }

std::string joinPath(const std::string& parent, const std::string& child) {
    if (parent.empty()) return child;
    if (child.empty()) return parent;
    return child[0] == '[' ? parent + child : parent + "." + child;
}

std::string indexPath(const std::string& parent, std::size_t index) {
    return parent + "[" + std::to_string(index) + "]";
}

const json& field(const json& object, const char* name, const std::string& where) {
    if (!object.is_object()) throw FieldError(where, "is not an object");
    const auto it = object.find(name);
    if (it == object.end()) throw FieldError(where, std::string("has no field '") + name + "'");
    return *it;
}

bool hasField(const json& object, const char* name) { return object.is_object() && object.contains(name); }

double number(const json& value, const std::string& where) {
    if (!value.is_number()) throw FieldError(where, "is not a number");
    return value.get<double>();
}

int integer(const json& value, const std::string& where, long long low, long long high) {
    if (!value.is_number_integer()) throw FieldError(where, "is not an integer");
    // Parsed non-negative integers are unsigned in nlohmann::json: one beyond long long is out of range too.
    const bool fits =
        !value.is_number_unsigned() || value.get<unsigned long long>() <= static_cast<unsigned long long>(LLONG_MAX);
    const long long v = fits ? value.get<long long>() : 0;
    if (!fits || v < low || v > high)
        throw FieldError(where,
                         "is " + value.dump() + ", outside " + std::to_string(low) + ".." + std::to_string(high));
    return static_cast<int>(v);
}

bool flag(const json& value, const std::string& where) {
    if (!value.is_boolean()) throw FieldError(where, "is not true or false");
    return value.get<bool>();
}

std::string text(const json& value, const std::string& where) {
    if (!value.is_string()) throw FieldError(where, "is not a string");
    return value.get<std::string>();
}

std::vector<std::string> strings(const json& value, const std::string& where) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < array(value, where).size(); ++i) out.push_back(text(value[i], indexPath(where, i)));
    return out;
}

Eigen::VectorXd vector(const json& value, const std::string& where, Eigen::Index size) {
    if (size >= 0 && static_cast<Eigen::Index>(array(value, where).size()) != size)
        throw FieldError(where, "has " + std::to_string(value.size()) + " values, expected " + std::to_string(size));
    Eigen::VectorXd out(array(value, where).size());
    for (std::size_t i = 0; i < value.size(); ++i) out[i] = number(value[i], indexPath(where, i));
    return out;
}

Eigen::MatrixXd matrix(const json& value, const std::string& where, Eigen::Index rows, Eigen::Index cols) {
    if (static_cast<Eigen::Index>(array(value, where).size()) != rows)
        throw FieldError(where, "has " + std::to_string(value.size()) + " rows, expected " + std::to_string(rows));
    // Every row's length is checked before anything is allocated (a huge `cols` from a bad file).
    if (cols < 0) cols = rows > 0 ? static_cast<Eigen::Index>(array(value[0], indexPath(where, 0)).size()) : 0;
    for (Eigen::Index r = 0; r < rows; ++r)
        if (static_cast<Eigen::Index>(array(value[r], indexPath(where, r)).size()) != cols)
            throw FieldError(indexPath(where, r),
                             "has " + std::to_string(value[r].size()) + " values, expected " + std::to_string(cols));
    Eigen::MatrixXd out(rows, cols);
    for (Eigen::Index r = 0; r < rows; ++r) out.row(r) = vector(value[r], indexPath(where, r), cols).transpose();
    return out;
}

Eigen::MatrixXcd complexRows(const json& value, const std::string& where, Eigen::Index rows, Eigen::Index cols) {
    const Eigen::MatrixXd pairs = matrix(value, where, rows, cols < 0 ? -1 : 2 * cols);
    if (pairs.cols() % 2 != 0) throw FieldError(where, "has rows of an odd length (they hold re, im pairs)");
    cols = pairs.cols() / 2;
    Eigen::MatrixXcd out(rows, cols);
    for (Eigen::Index r = 0; r < rows; ++r)
        for (Eigen::Index c = 0; c < cols; ++c) out(r, c) = std::complex<double>(pairs(r, 2 * c), pairs(r, 2 * c + 1));
    return out;
}

json vectorJson(const Eigen::VectorXd& v) { return json(std::vector<double>(v.data(), v.data() + v.size())); }

json matrixJson(const Eigen::MatrixXd& m) {
    json rows = json::array();
    for (Eigen::Index r = 0; r < m.rows(); ++r) rows.push_back(vectorJson(m.row(r).transpose()));
    return rows;
}

json complexRowsJson(const Eigen::MatrixXcd& m) {
    json rows = json::array();
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
        std::vector<double> row;
        for (Eigen::Index c = 0; c < m.cols(); ++c) row.insert(row.end(), {m(r, c).real(), m(r, c).imag()});
        rows.push_back(row);
    }
    return rows;
}

json parseDocument(const std::string& source, const std::string& fileName) {
    try {
        return json::parse(source);
    } catch (const json::parse_error& error) {
        int line = 0, column = 0;
        lineAndColumn(source, error.byte > 0 ? error.byte - 1 : 0, line, column);
        throw InputError({Severity::Error, fileName, line, column, std::string("not valid JSON: ") + error.what()});
    } catch (const json::exception& error) {  // out_of_range: a number beyond double
        throw InputError({Severity::Error, fileName, 0, 0, std::string("not valid JSON: ") + error.what()});
    }
}

}  // namespace anechoic::json_read
