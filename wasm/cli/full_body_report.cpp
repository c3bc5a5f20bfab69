// Text and JSON of the full-body model (full_body_report.hpp).
#include "full_body_report.hpp"

#include <iomanip>
#include <sstream>

namespace anechoic::cli {

Json fullBodyJson(const FullBodySummary& f) {
    Json perDof = Json::array();
    for (std::size_t d = 0; d < f.dofs.size(); ++d) perDof.push_back({{"dof", f.dofs[d]}, {"vaf", f.vafPerDof[d]}});
    return {{"sources", f.sources}, {"samples", f.samples}, {"dofs", f.dofs.size()},
            {"vaf", f.vaf},         {"gamma", f.gamma},     {"vafPerDof", perDof}};
}

void printFullBody(std::ostream& out, const FullBodySummary& f, double seconds) {
    if (!f.fitted) {
        out << "full-body model: not fitted (rotations follow the styles' mean cycles)\n";
        return;
    }
    out << std::fixed << std::setprecision(4) << "full-body model (synthesis): " << f.dofs.size()
        << " DoFs (each joint's rotation vector relative to its mean pose), " << f.samples
        << " samples, n = " << f.sources << ", VAF " << f.vaf << ", fitted in " << std::setprecision(1) << seconds
        << " s\n"
        << std::setprecision(4);
    for (std::size_t d = 0; d < f.dofs.size(); ++d) {
        std::ostringstream cell;
        cell << std::fixed << std::setprecision(4) << f.dofs[d] << ' ' << f.vafPerDof[d];
        out << (d % 4 == 0 ? "  " : "") << std::left << std::setw(30) << cell.str() << std::right
            << (d % 4 == 3 || d + 1 == f.dofs.size() ? "\n" : "");
    }
    out << std::defaultfloat;
}

}  // namespace anechoic::cli
