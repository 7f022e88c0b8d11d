// `mvrp compare BASE NEW`: a CI gate for users. Compares two sweep directories' summary.csv per
// detector, estimator and metric and says which metrics got worse than their tolerance.
//
// A metric is worse when it moved in its bad direction by more than abs + rel * |base| (lower is
// better unless the tolerance says `higher`, as for share_ok). The default tolerances cover N_miss,
// the six mean |e| and the share of `ok` frames; a tolerances CSV
//     detector,estimator,metric,abs,rel[,better]
// adds rows after them (`*` matches any detector or estimator; the last matching row wins; abs
// `off` stops comparing that metric), so any column of summary.csv can be gated, the integrity
// columns included. A detector and estimator in BASE but not in NEW, or a gated column that BASE
// has and NEW lacks, is worse. The paper's reference rows are not compared. A comparison of
// nothing is bad input (CheckComparable, and no compared metric at all), not a pass.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace mvrp {

struct Tolerance {
  std::string detector = "*", estimator = "*", metric;
  double abs = 0, rel = 0;
  bool higher_is_better = false;
  bool off = false;
  std::string where;  // "FILE:LINE" of a tolerances CSV row ("" for the defaults)
  int column = 1;     // the metric's column in that row
};
std::vector<Tolerance> DefaultTolerances();
// Reads a tolerances CSV (header detector,estimator,metric,abs,rel[,better]); "" or a located
// error.
std::string ReadTolerancesCsv(const std::string& path, std::vector<Tolerance>* out);

// summary.csv as read: per (detector, estimator) in file order, each column's value.
struct SummaryTable {
  std::vector<std::string> columns;
  std::vector<std::pair<std::string, std::string>> keys;
  std::map<std::pair<std::string, std::string>, std::map<std::string, double>> values;
};
// Reads DIR/summary.csv; "" or a located error.
std::string ReadSummaryCsv(const std::string& dir, SummaryTable* out);

// "" when BASE can be compared under the tolerances, else why not (a CI gate must not pass
// vacuously): BASE has no detector rows, or a tolerances CSV row names a metric that is not a
// column of BASE's summary.csv, or a detector/estimator that matches none of its rows.
std::string CheckComparable(const SummaryTable& base, const std::string& base_dir,
                            const std::vector<Tolerance>& tolerances);

struct CompareRow {
  std::string detector, estimator, metric;
  double base = 0, now = 0, tolerance = 0;
  bool higher_is_better = false;
  enum Verdict { kWithin, kBetter, kWorse, kMissing } verdict = kWithin;
};
struct CompareResult {
  std::vector<CompareRow> rows;  // worse and missing first, then the rest, each in BASE's order
  int worse = 0;                 // worse or missing
};
CompareResult Compare(const SummaryTable& base, const SummaryTable& now,
                      const std::vector<Tolerance>& tolerances);
// A Markdown report fit for a pull-request comment: a headline, the rows worse than their
// tolerance, and every compared row in a collapsed <details> table.
std::string CompareMarkdown(const CompareResult& result, const std::string& base_name,
                            const std::string& new_name);

}  // namespace mvrp
