// The CLI's --json documents (docs/cli.md) as nlohmann JSON, the library the core's model file
// uses: the pieces shared by inspect and analyze, and the one way a document is printed.
#pragma once

#include "diagnostics.hpp"
#include "gait_cycles.hpp"
#include "joint_roles.hpp"
#include "motion.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace anechoic::cli {

// Members keep the order they were set in: the documented schema's order.
using Json = nlohmann::ordered_json;

// {severity, file, line, column, message, text}
Json diagnosticJson(const Diagnostic& d);
// {role: joint name or null, ...}
Json rolesJson(const Motion& motion, const JointRoles& roles);
// {usable, reason, method, cycles: [...], keptCycles, cycleDuration, cadence, speed, unitScale, notes}
Json gaitJson(const GaitAnalysis& gait);
// An array of numbers; a matrix is an array of rows.
Json vectorJson(const Eigen::VectorXd& v);
Json matrixJson(const Eigen::MatrixXd& m);

// One line on stdout. Numbers in the shortest form that reads back to the same double; NaN and
// infinities as null; bytes that are not UTF-8 (e.g. in a file name) as U+FFFD.
void printDocument(const Json& document);

}  // namespace anechoic::cli
