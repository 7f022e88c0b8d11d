// `mvrp compare BASE NEW [--tolerances FILE]`: prints the Markdown report of sim/compare.h and
// exits 1 when a metric is worse than its tolerance (2 on bad input).
#include <iostream>

#include "app/commands.h"
#include "sim/report/compare.h"

namespace mvrp {

int RunCompareCommand(const CompareCommandOptions& o) {
  const std::string &base = o.base, &now = o.now, &tolerances_path = o.tolerances;
  std::vector<Tolerance> tolerances = DefaultTolerances();
  SummaryTable b, n;
  std::string err;
  if (!tolerances_path.empty()) err = ReadTolerancesCsv(tolerances_path, &tolerances);
  if (err.empty()) err = ReadSummaryCsv(base, &b);
  if (err.empty()) err = ReadSummaryCsv(now, &n);
  if (err.empty()) err = CheckComparable(b, base, tolerances);
  if (!err.empty()) return ReportBadInput("compare", err);
  const CompareResult result = Compare(b, n, tolerances);
  if (result.rows.empty())
    return ReportBadInput("compare", base +
                                         "/summary.csv: no metric was compared (every "
                                         "tolerance is off or names a column BASE lacks)");
  std::cout << CompareMarkdown(result, base, now);
  return result.worse > 0 ? kExitFailure : 0;
}

}  // namespace mvrp
