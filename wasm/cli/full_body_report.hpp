// The full-body model of a synthesis model (synthesis.hpp FullBodySummary, issue #15 item 2) as
// text (analyze --out, synth --fit) and as the "fullBody" member of analyze --json (docs/cli.md).
#pragma once

#include "report_json.hpp"
#include "synthesis.hpp"

#include <ostream>

namespace anechoic::cli {

Json fullBodyJson(const FullBodySummary& summary);
// One line (overall VAF, rows, fit time), then the VAF of every DoF, four to a line.
void printFullBody(std::ostream& out, const FullBodySummary& summary, double seconds);

}  // namespace anechoic::cli
