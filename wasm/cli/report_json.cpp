#include "report_json.hpp"

namespace anechoic::cli {

void writeDiagnostic(JsonWriter& json, const Diagnostic& d) {
    json.beginObject()
        .field("severity", d.severity == Severity::Error ? "error" : "warning")
        .field("file", d.file)
        .field("line", d.line)
        .field("column", d.column)
        .field("message", d.message)
        .field("text", d.toString())
        .endObject();
}

void writeRoles(JsonWriter& json, const Motion& motion, const JointRoles& roles) {
    json.beginObject();
    for (int r = 0; r < kBodyRoleCount; ++r) {
        json.key(roleName(roleAt(r)));
        if (roles.joint[r] >= 0)
            json.value(motion.joints[static_cast<std::size_t>(roles.joint[r])].name);
        else
            json.null();
    }
    json.endObject();
}

void writeGait(JsonWriter& json, const GaitAnalysis& gait) {
    json.beginObject()
        .field("usable", gait.usable)
        .field("reason", gait.reason)
        .field("method", cycleMethodName(gait.method));
    json.key("cycles").beginArray();
    for (const GaitCycle& c : gait.cycles)
        json.beginObject()
            .field("startFrame", c.startFrame)
            .field("endFrame", c.endFrame)
            .field("duration", c.duration)
            .field("speed", c.speed)
            .field("startFoot", footName(c.startFoot))
            .field("otherContactPhase", c.otherContactPhase)
            .field("kept", c.kept)
            .field("rejection", c.rejection)
            .endObject();
    json.endArray()
        .field("keptCycles", gait.keptCycles)
        .field("cycleDuration", gait.cycleDuration)
        .field("cadence", gait.cadence)
        .field("speed", gait.speed)
        .field("unitScale", gait.unitScale)
        .field("unitScaleInferred", gait.unitScaleInferred)
        .field("notes", gait.notes)
        .endObject();
}

}  // namespace anechoic::cli
