// Conversions at the JS boundary, shared by every bindings file. No logic of its own.
//
// Rules: arrays cross as copies (a view of the wasm heap detaches when memory grows);
// a C++ exception becomes a JS Error carrying what() intact.
#pragma once

#include "diagnostics.hpp"

#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <Eigen/Core>

#include <exception>
#include <string>
#include <vector>

namespace anechoic::bindings {

using emscripten::val;

// A fresh JS typed array holding a copy of the data.
template <typename T>
val copyToTypedArray(const T* data, std::size_t size) {
    return val(emscripten::typed_memory_view(size, data)).call<val>("slice");
}
template <typename T>
val copyToTypedArray(const std::vector<T>& v) {
    return copyToTypedArray(v.data(), v.size());
}
// Eigen matrices cross row-major, as {rows, cols, data: Float64Array}.
inline val matrixToJs(const Eigen::MatrixXd& m) {
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rowMajor = m;
    val out = val::object();
    out.set("rows", static_cast<int>(m.rows()));
    out.set("cols", static_cast<int>(m.cols()));
    out.set("data", copyToTypedArray(rowMajor.data(), static_cast<std::size_t>(rowMajor.size())));
    return out;
}

// Any JS array or typed array of numbers, copied in.
inline std::vector<double> toDoubles(const val& array) {
    return emscripten::convertJSArrayToNumberVector<double>(array);
}
inline Eigen::MatrixXd matrixFromJs(const val& data, int rows, int cols) {
    const std::vector<double> values = toDoubles(data);
    if (rows < 0 || cols < 0 || values.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols))
        throw std::invalid_argument("matrix of " + std::to_string(rows) + " x " + std::to_string(cols) + " needs " +
                                    std::to_string(static_cast<long long>(rows) * cols) + " values, got " +
                                    std::to_string(values.size()));
    return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(values.data(), rows,
                                                                                                    cols);
}

inline val diagnosticToJs(const Diagnostic& d) {
    val out = val::object();
    out.set("severity", std::string(d.severity == Severity::Error ? "error" : "warning"));
    out.set("file", d.file);
    out.set("line", d.line);
    out.set("column", d.column);
    out.set("message", d.message);
    out.set("text", d.toString());
    return out;
}

[[noreturn]] inline void throwJsError(const std::string& message) { val::global("Error").new_(message).throw_(); }

// Runs f and turns any C++ exception into a JS Error with the same message.
template <typename F>
auto guarded(F&& f) -> decltype(f()) {
    try {
        return f();
    } catch (const std::exception& error) {
        throwJsError(error.what());
    } catch (...) {
        throwJsError("unknown C++ exception");
    }
}

}  // namespace anechoic::bindings
