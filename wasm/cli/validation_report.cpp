#include "validation_report.hpp"

#include <iomanip>
#include <iostream>

namespace anechoic::cli {

Json validationJson(const ActorValidation& v, double seconds) {
    Json json = {{"by", v.groupBy}, {"done", v.done}, {"reason", v.reason}};
    if (!v.done) return json;
    json["groups"] = v.actors;
    json["seconds"] = seconds;
    Json curves = Json::array();
    for (std::size_t m = 0; m < v.curves.methods.size(); ++m)
        curves.push_back({{"method", baselineMethodName(v.curves.methods[m])},
                          {"n", v.curves.sources},
                          {"inSampleVaf", v.curves.inSampleVaf[m]},
                          {"heldOutVaf", v.curves.heldOutVaf[m]}});
    json["curves"] = curves;
    json["chosen"] = {
        {"method", baselineMethodName(v.curves.methods.back())}, {"n", v.chosenSources}, {"rule", v.chosenRule}};
    const StyleConfusion& c = v.confusion;
    Json counts = Json::array();  // whole numbers, not matrixJson's doubles
    for (Eigen::Index i = 0; i < c.counts.rows(); ++i) {
        Json row = Json::array();
        for (Eigen::Index j = 0; j < c.counts.cols(); ++j) row.push_back(c.counts(i, j));
        counts.push_back(row);
    }
    json["classification"] = {{"sources", c.sources}, {"classifier", c.classifier}, {"styles", c.styles},
                              {"confusion", counts},  {"samples", c.samples},       {"accuracy", c.accuracy},
                              {"chance", c.chance}};
    return json;
}

void printValidation(const ActorValidation& v, double seconds) {
    std::cout << "\nleave-one-" << v.groupBy << "-out validation";
    if (!v.done) {
        std::cout << ": not done: " << v.reason << '\n';
        return;
    }
    std::cout << " (" << v.actors.size() << " " << v.groupBy << "s, " << std::fixed << std::setprecision(1) << seconds
              << " s): VAF in-sample / held-out\n"
              << std::setw(20) << "n";
    for (int n : v.curves.sources) std::cout << std::setw(16) << n;
    for (std::size_t m = 0; m < v.curves.methods.size(); ++m) {
        std::cout << '\n' << std::setw(20) << baselineMethodName(v.curves.methods[m]);
        for (std::size_t k = 0; k < v.curves.sources.size(); ++k)
            std::cout << std::setw(8) << std::setprecision(4) << v.curves.inSampleVaf[m][k] << " / " << std::setw(6)
                      << v.curves.heldOutVaf[m][k];
    }
    std::cout << "\nchosen " << v.chosenRule << '\n';
    const StyleConfusion& c = v.confusion;
    std::cout << "style from the weights (n = " << c.sources << ", " << c.classifier << "): accuracy "
              << std::setprecision(3) << c.accuracy << ", chance " << c.chance << " (" << c.samples
              << " samples)\nconfusion (rows: true style, columns: predicted)\n"
              << std::setw(14) << "";
    for (const std::string& s : c.styles) std::cout << std::setw(10) << s;
    for (std::size_t i = 0; i < c.styles.size(); ++i) {
        std::cout << '\n' << std::setw(14) << c.styles[i];
        for (std::size_t j = 0; j < c.styles.size(); ++j)
            std::cout << std::setw(10) << c.counts(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    }
    std::cout << '\n';
}

}  // namespace anechoic::cli
