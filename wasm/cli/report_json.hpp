// JSON pieces shared by the --json documents of inspect and analyze (docs/cli.md).
#pragma once

#include "diagnostics.hpp"
#include "gait_cycles.hpp"
#include "joint_roles.hpp"
#include "json_writer.hpp"
#include "motion.hpp"

namespace anechoic::cli {

// {severity, file, line, column, message, text}
void writeDiagnostic(JsonWriter& json, const Diagnostic& d);
// {role: joint name or null, ...}
void writeRoles(JsonWriter& json, const Motion& motion, const JointRoles& roles);
// {usable, reason, method, cycles: [...], keptCycles, cycleDuration, cadence, speed, unitScale, notes}
void writeGait(JsonWriter& json, const GaitAnalysis& gait);

}  // namespace anechoic::cli
