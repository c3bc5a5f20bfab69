#include "report_json.hpp"

#include <iostream>

namespace anechoic::cli {

Json diagnosticJson(const Diagnostic& d) {
    return {{"severity", d.severity == Severity::Error ? "error" : "warning"},
            {"file", d.file},
            {"line", d.line},
            {"column", d.column},
            {"message", d.message},
            {"text", d.toString()}};
}

Json rolesJson(const Motion& motion, const JointRoles& roles) {
    Json out = Json::object();
    for (int r = 0; r < kBodyRoleCount; ++r)
        out[roleName(roleAt(r))] =
            roles.joint[r] >= 0 ? Json(motion.joints[static_cast<std::size_t>(roles.joint[r])].name) : Json(nullptr);
    return out;
}

Json gaitJson(const GaitAnalysis& gait) {
    Json cycles = Json::array();
    for (const GaitCycle& c : gait.cycles)
        cycles.push_back({{"startFrame", c.startFrame},
                          {"endFrame", c.endFrame},
                          {"duration", c.duration},
                          {"speed", c.speed},
                          {"startFoot", footName(c.startFoot)},
                          {"otherContactPhase", c.otherContactPhase},
                          {"kept", c.kept},
                          {"rejection", c.rejection}});
    return {{"usable", gait.usable},
            {"reason", gait.reason},
            {"method", cycleMethodName(gait.method)},
            {"cycles", cycles},
            {"keptCycles", gait.keptCycles},
            {"cycleDuration", gait.cycleDuration},
            {"cadence", gait.cadence},
            {"speed", gait.speed},
            {"unitScale", gait.unitScale},
            {"unitScaleInferred", gait.unitScaleInferred},
            {"notes", gait.notes}};
}

Json vectorJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

Json matrixJson(const Eigen::MatrixXd& m) {
    Json rows = Json::array();
    for (Eigen::Index i = 0; i < m.rows(); ++i) rows.push_back(vectorJson(m.row(i).transpose()));
    return rows;
}

void printDocument(const Json& document) {
    std::cout << document.dump(-1, ' ', false, Json::error_handler_t::replace) << '\n';
}

}  // namespace anechoic::cli
