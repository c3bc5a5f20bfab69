#include "validation_report.hpp"

#include <iomanip>
#include <iostream>

namespace anechoic::cli {

void writeValidation(JsonWriter& json, const ActorValidation& v, double seconds) {
    json.beginObject().field("by", v.groupBy).field("done", v.done).field("reason", v.reason);
    if (!v.done) {
        json.endObject();
        return;
    }
    json.field("groups", v.actors).field("seconds", seconds);
    json.key("curves").beginArray();
    for (std::size_t m = 0; m < v.curves.methods.size(); ++m) {
        std::vector<double> n(v.curves.sources.begin(), v.curves.sources.end());
        json.beginObject()
            .field("method", baselineMethodName(v.curves.methods[m]))
            .field("n", n)
            .field("inSampleVaf", v.curves.inSampleVaf[m])
            .field("heldOutVaf", v.curves.heldOutVaf[m])
            .endObject();
    }
    json.endArray();
    json.key("chosen")
        .beginObject()
        .field("method", baselineMethodName(v.curves.methods.back()))
        .field("n", v.chosenSources)
        .field("rule", v.chosenRule)
        .endObject();
    const StyleConfusion& c = v.confusion;
    json.key("classification")
        .beginObject()
        .field("sources", c.sources)
        .field("classifier", c.classifier)
        .field("styles", c.styles)
        .field("confusion", Eigen::MatrixXd(c.counts.cast<double>()))
        .field("samples", c.samples)
        .field("accuracy", c.accuracy)
        .field("chance", c.chance)
        .endObject();
    json.endObject();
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
