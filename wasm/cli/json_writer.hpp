// A minimal streaming JSON writer for the CLI's --json documents (no library on the machine
// fits; this one only writes). Commas and nesting are tracked; NaN and infinities become null.
#pragma once

#include <Eigen/Core>

#include <ostream>
#include <string>
#include <vector>

namespace anechoic::cli {

class JsonWriter {
public:
    explicit JsonWriter(std::ostream& out) : out_(out) {}
    JsonWriter& beginObject();
    JsonWriter& endObject();
    JsonWriter& beginArray();
    JsonWriter& endArray();
    JsonWriter& key(const std::string& name);  // inside an object, before its value
    JsonWriter& value(const std::string& text);
    JsonWriter& value(const char* text) { return value(std::string(text)); }
    JsonWriter& value(double number);
    JsonWriter& value(int number);
    JsonWriter& value(long long number);
    JsonWriter& value(std::size_t number) { return value(static_cast<long long>(number)); }
    JsonWriter& value(bool flag);
    JsonWriter& null();
    JsonWriter& value(const std::vector<double>& numbers);
    JsonWriter& value(const std::vector<std::string>& texts);
    JsonWriter& value(const Eigen::VectorXd& numbers);
    // Row-major array of arrays.
    JsonWriter& value(const Eigen::MatrixXd& matrix);
    template <typename T>
    JsonWriter& field(const std::string& name, const T& v) {
        key(name);
        return value(v);
    }

private:
    void separate();
    std::ostream& out_;
    std::vector<bool> first_{true};  // per open container: no element written yet
    bool afterKey_ = false;
};

std::string jsonEscape(const std::string& text);

}  // namespace anechoic::cli
