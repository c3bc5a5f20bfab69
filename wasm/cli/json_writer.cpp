#include "json_writer.hpp"

#include <cmath>
#include <cstdio>

namespace anechoic::cli {

std::string jsonEscape(const std::string& text) {
    std::string out;
    for (const char c : text) {
        switch (c) {
            case '"':
                out += "\\\"";
                break;
            case '\\':
                out += "\\\\";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\r':
                out += "\\r";
                break;
            case '\t':
                out += "\\t";
                break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) {
                    char buffer[8];
                    std::snprintf(buffer, sizeof buffer, "\\u%04x",
                                  static_cast<unsigned>(static_cast<unsigned char>(c)));
                    out += buffer;
                } else {
                    out += c;
                }
        }
    }
    return out;
}

void JsonWriter::separate() {
    if (afterKey_) {
        afterKey_ = false;
        return;
    }
    if (!first_.back()) out_ << ',';
    first_.back() = false;
}

JsonWriter& JsonWriter::beginObject() {
    separate();
    out_ << '{';
    first_.push_back(true);
    return *this;
}
JsonWriter& JsonWriter::endObject() {
    first_.pop_back();
    out_ << '}';
    return *this;
}
JsonWriter& JsonWriter::beginArray() {
    separate();
    out_ << '[';
    first_.push_back(true);
    return *this;
}
JsonWriter& JsonWriter::endArray() {
    first_.pop_back();
    out_ << ']';
    return *this;
}
JsonWriter& JsonWriter::key(const std::string& name) {
    separate();
    out_ << '"' << jsonEscape(name) << "\":";
    afterKey_ = true;
    return *this;
}
JsonWriter& JsonWriter::value(const std::string& text) {
    separate();
    out_ << '"' << jsonEscape(text) << '"';
    return *this;
}
JsonWriter& JsonWriter::value(double number) {
    separate();
    if (!std::isfinite(number)) {
        out_ << "null";
        return *this;
    }
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", number);  // round-trips exactly
    out_ << buffer;
    return *this;
}
JsonWriter& JsonWriter::value(int number) { return value(static_cast<long long>(number)); }
JsonWriter& JsonWriter::value(long long number) {
    separate();
    out_ << number;
    return *this;
}
JsonWriter& JsonWriter::value(bool flag) {
    separate();
    out_ << (flag ? "true" : "false");
    return *this;
}
JsonWriter& JsonWriter::null() {
    separate();
    out_ << "null";
    return *this;
}
JsonWriter& JsonWriter::value(const std::vector<double>& numbers) {
    beginArray();
    for (double v : numbers) value(v);
    return endArray();
}
JsonWriter& JsonWriter::value(const std::vector<std::string>& texts) {
    beginArray();
    for (const std::string& t : texts) value(t);
    return endArray();
}
JsonWriter& JsonWriter::value(const Eigen::VectorXd& numbers) {
    beginArray();
    for (Eigen::Index i = 0; i < numbers.size(); ++i) value(numbers[i]);
    return endArray();
}
JsonWriter& JsonWriter::value(const Eigen::MatrixXd& matrix) {
    beginArray();
    for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
        beginArray();
        for (Eigen::Index j = 0; j < matrix.cols(); ++j) value(matrix(i, j));
        endArray();
    }
    return endArray();
}

}  // namespace anechoic::cli
