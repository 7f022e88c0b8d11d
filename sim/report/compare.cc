#include "sim/report/compare.h"
#include "sim/scene/scene.h"
#include "util/format.h"
#include "util/input_file.h"
#include "util/text.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace mvrp {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// 1-based column of field i of a comma-separated line.
int Column(const std::vector<std::string>& fields, size_t i) {
  int c = 1;
  for (size_t k = 0; k < i; ++k) c += static_cast<int>(fields[k].size()) + 1;
  return c;
}

bool Matches(const std::string& pattern, const std::string& value) {
  return pattern == "*" || pattern == value;
}

std::string Fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.4f", v + 0.0);
  return b;
}

std::string Change(const CompareRow& r) {
  char b[96];
  const double d = r.now - r.base;
  if (r.base != 0)
    std::snprintf(b, sizeof b, "%+.4f (%+.1f%%)", d + 0.0, 100.0 * d / std::fabs(r.base));
  else
    std::snprintf(b, sizeof b, "%+.4f", d + 0.0);
  return b;
}

const char* VerdictText(CompareRow::Verdict v) {
  switch (v) {
    case CompareRow::kWorse:
      return "❌ worse";
    case CompareRow::kMissing:
      return "❌ missing in NEW";
    case CompareRow::kBetter:
      return "✅ better";
    default:
      return "within";
  }
}

void Table(std::ostringstream& md, const std::vector<const CompareRow*>& rows) {
  md << "| detector | estimator | metric | base | new | change | tolerance | |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const CompareRow* r : rows) {
    md << "| " << r->detector << " | " << r->estimator << " | " << r->metric << " | "
       << Fmt(r->base) << " | "
       << (r->verdict == CompareRow::kMissing ? std::string("—") : Fmt(r->now)) << " | "
       << (r->verdict == CompareRow::kMissing ? std::string("—") : Change(*r)) << " | "
       << (r->higher_is_better ? "−" : "+") << Fmt(r->tolerance) << " | " << VerdictText(r->verdict)
       << " |\n";
  }
}

}  // namespace

std::vector<Tolerance> DefaultTolerances() {
  std::vector<Tolerance> t;
  auto add = [&](const char* m, double abs, double rel, bool higher = false) {
    Tolerance x;
    x.metric = m;
    x.abs = abs;
    x.rel = rel;
    x.higher_is_better = higher;
    t.push_back(x);
  };
  add("n_miss", 0.05, 0.05);
  for (const char* m : {"e_x", "e_y", "e_z"}) add(m, 0.002, 0.05);
  for (const char* m : {"e_psi", "e_theta", "e_phi"}) add(m, 0.005, 0.05);
  add("share_ok", 0.01, 0, true);
  return t;
}

std::string ReadTolerancesCsv(const std::string& path, std::vector<Tolerance>* out) {
  bool seen_header = false;
  const char* kHeader = "detector,estimator,metric,abs,rel";
  std::string err = ForEachInputLine(path, kMaxCsvFileBytes, [&](int ln, std::string_view view) {
    const std::string line(view);
    if (!seen_header) {
      if (line.rfind(kHeader, 0) != 0)
        return Located(path, ln, 1,
                       "expected the header detector,estimator,metric,abs,rel[,better], got '" +
                           ShownText(line) + "'");
      seen_header = true;
      return std::string();
    }
    if (IsBlankLine(view) || line[0] == '#') return std::string();
    const auto f = Split(line);
    if (f.size() < 5 || f.size() > 6)
      return Located(path, ln, 1, "expected 5 or 6 columns, got " + std::to_string(f.size()));
    Tolerance t;
    t.detector = f[0];
    t.estimator = f[1];
    t.metric = f[2];
    t.where = path + ":" + std::to_string(ln);
    t.column = Column(f, 2);
    if (t.detector.empty() || t.estimator.empty() || t.metric.empty())
      return Located(path, ln, 1, "detector, estimator, metric: expected a name or *, got ''");
    if (f[3] == "off") {
      t.off = true;
    } else if (!ParseDecimal(f[3], &t.abs) || t.abs < 0) {
      return Located(path, ln, Column(f, 3),
                     "abs: expected a non-negative number or off, got '" + ShownText(f[3]) + "'");
    }
    if (!t.off && (!ParseDecimal(f[4], &t.rel) || t.rel < 0))
      return Located(path, ln, Column(f, 4),
                     "rel: expected a non-negative number, got '" + ShownText(f[4]) + "'");
    if (f.size() == 6) {
      if (f[5] != "lower" && f[5] != "higher")
        return Located(path, ln, Column(f, 5),
                       "better: expected lower or higher, got '" + ShownText(f[5]) + "'");
      t.higher_is_better = f[5] == "higher";
    }
    out->push_back(t);
    return std::string();
  });
  if (err.empty() && !seen_header)
    return Located(path, 1, 1,
                   "expected the header detector,estimator,metric,abs,rel[,better], got an empty "
                   "file");
  return err;
}

std::string ReadSummaryCsv(const std::string& dir, SummaryTable* out) {
  const std::string path = dir + "/summary.csv";
  *out = SummaryTable();
  bool seen_header = false;
  std::string err = ForEachInputLine(path, kMaxCsvFileBytes, [&](int ln, std::string_view view) {
    const std::string line(view);
    if (!seen_header) {
      if (line.rfind("detector,estimator,", 0) != 0)
        return Located(path, ln, 1, "expected a summary.csv header starting detector,estimator,");
      out->columns = Split(line);
      seen_header = true;
      return std::string();
    }
    if (line.empty()) return std::string();
    const auto f = Split(line);
    if (f.size() != out->columns.size())
      return Located(path, ln, 1,
                     "expected " + std::to_string(out->columns.size()) + " columns, got " +
                         std::to_string(f.size()));
    if (f[1] == "paper") return std::string();  // the paper's reference rows
    const auto key = std::make_pair(f[0], f[1]);
    if (out->values.count(key))
      return Located(
          path, ln, 1,
          "a second row for detector " + ShownText(f[0]) + ", estimator " + ShownText(f[1]));
    auto& values = out->values[key];
    out->keys.push_back(key);
    for (size_t k = 2; k < f.size(); ++k) {
      double v = 0;
      if (f[k].empty()) continue;
      if (!ParseDecimal(f[k], &v))
        return Located(path, ln, Column(f, k),
                       out->columns[k] + ": expected a number, got '" + ShownText(f[k]) + "'");
      values[out->columns[k]] = v;
    }
    return std::string();
  });
  if (!err.empty())
    return err.rfind(path + ": cannot read", 0) == 0 ? err + " (expected a sweep directory)" : err;
  if (!seen_header)
    return Located(path, 1, 1, "expected a summary.csv header starting detector,estimator,");
  return "";
}

std::string CheckComparable(const SummaryTable& base, const std::string& base_dir,
                            const std::vector<Tolerance>& tolerances) {
  const std::string summary = base_dir + "/summary.csv";
  if (base.keys.empty())
    return summary + ": no detector rows (only a header): there is nothing to compare";
  for (const auto& t : tolerances) {
    if (t.where.empty()) continue;  // the defaults gate whatever BASE has
    const std::string at = t.where + ":";
    if (std::find(base.columns.begin() + 2, base.columns.end(), t.metric) == base.columns.end())
      return at + std::to_string(t.column) + ": metric: '" + ShownText(t.metric) +
             "' is not a column of " + summary + " (a gate must name what it compares)";
    bool any = false;
    for (const auto& key : base.keys)
      any = any || (Matches(t.detector, key.first) && Matches(t.estimator, key.second));
    if (!any)
      return at + "1: detector, estimator: " + ShownText(t.detector) + ", " +
             ShownText(t.estimator) + " match no row of " + summary;
  }
  return "";
}

CompareResult Compare(const SummaryTable& base, const SummaryTable& now,
                      const std::vector<Tolerance>& tolerances) {
  std::vector<CompareRow> bad, rest;
  // Metrics in the order the tolerances first name them.
  std::vector<std::string> metrics;
  for (const auto& t : tolerances)
    if (std::find(metrics.begin(), metrics.end(), t.metric) == metrics.end())
      metrics.push_back(t.metric);
  for (const auto& key : base.keys) {
    const auto& b = base.values.at(key);
    const auto it = now.values.find(key);
    for (const auto& metric : metrics) {
      const Tolerance* tol = nullptr;
      for (const auto& t : tolerances)
        if (t.metric == metric && Matches(t.detector, key.first) &&
            Matches(t.estimator, key.second))
          tol = &t;
      if (!tol || tol->off) continue;
      const auto bv = b.find(metric);
      if (bv == b.end()) continue;  // a column BASE does not have (an older sweep)
      CompareRow r;
      r.detector = key.first;
      r.estimator = key.second;
      r.metric = metric;
      r.base = bv->second;
      r.tolerance = tol->abs + tol->rel * std::fabs(r.base);
      r.higher_is_better = tol->higher_is_better;
      std::map<std::string, double>::const_iterator nv;
      if (it == now.values.end() || (nv = it->second.find(metric)) == it->second.end()) {
        r.verdict = CompareRow::kMissing;
        bad.push_back(r);
        continue;
      }
      r.now = nv->second;
      const double worse_by = r.higher_is_better ? r.base - r.now : r.now - r.base;
      // A hair of slack for values printed with 4-5 decimals.
      if (worse_by > r.tolerance + 1e-9)
        r.verdict = CompareRow::kWorse;
      else if (-worse_by > r.tolerance + 1e-9)
        r.verdict = CompareRow::kBetter;
      (r.verdict == CompareRow::kWorse ? bad : rest).push_back(r);
    }
  }
  CompareResult out;
  out.worse = static_cast<int>(bad.size());
  out.rows = std::move(bad);
  out.rows.insert(out.rows.end(), rest.begin(), rest.end());
  return out;
}

std::string CompareMarkdown(const CompareResult& result, const std::string& base_name,
                            const std::string& new_name) {
  std::ostringstream md;
  const size_t n = result.rows.size();
  int better = 0;
  for (const auto& r : result.rows) better += r.verdict == CompareRow::kBetter;
  md << "### mvrp compare: " << (result.worse ? "❌ " : "✅ ") << result.worse << " of " << n
     << " metrics worse than their tolerance";
  if (better) md << ", " << better << " better";
  md << "\n\nBASE `" << base_name << "`, NEW `" << new_name
     << "`. Tolerance: the change allowed in the bad direction (+ for lower is better, − for "
        "higher).\n\n";
  std::vector<const CompareRow*> worse, all;
  for (const auto& r : result.rows) {
    all.push_back(&r);
    if (r.verdict == CompareRow::kWorse || r.verdict == CompareRow::kMissing) worse.push_back(&r);
  }
  if (!worse.empty()) {
    Table(md, worse);
    md << "\n";
  }
  md << "<details><summary>All " << n << " compared metrics</summary>\n\n";
  Table(md, all);
  md << "\n</details>\n";
  return md.str();
}

}  // namespace mvrp
