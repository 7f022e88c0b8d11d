// `mvrp compare BASE NEW [--tolerances FILE]`: prints the Markdown report of sim/compare.h and
// exits 1 when a metric is worse than its tolerance (2 on bad input).
#include <iostream>

#include "sim/commands.h"
#include "sim/compare.h"

namespace mvrp {

int RunCompareCommand(const std::string& base, const std::string& now,
                      const std::string& tolerances_path) {
  std::vector<Tolerance> tolerances = DefaultTolerances();
  SummaryTable b, n;
  std::string err;
  if (!tolerances_path.empty()) err = ReadTolerancesCsv(tolerances_path, &tolerances);
  if (err.empty()) err = ReadSummaryCsv(base, &b);
  if (err.empty()) err = ReadSummaryCsv(now, &n);
  if (!err.empty()) {
    std::cerr << "mvrp compare: " << OneLine(err) << "\n";
    return kExitBadInput;
  }
  const CompareResult result = Compare(b, n, tolerances);
  std::cout << CompareMarkdown(result, base, now);
  return result.worse > 0 ? kExitFailure : 0;
}

}  // namespace mvrp
