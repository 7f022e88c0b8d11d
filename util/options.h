// One way to declare options: every options struct lists each of its fields once, in a
// `template <class V> void Visit(V&& v)` member, as
//     v("key", field, Closed(lo, hi), "one-line meaning");
// (the field's type and default come from the struct itself). From that one declaration come the
// reader (setting fields by key), Check() (CheckFields: the first field outside its range, in
// declaration order), the resolved values (`mvrp scene` JSON) and the docs' key tables
// (`mvrp options --markdown`, checked against docs/scenes.md by a test).
//
// Ranges: Closed [lo, hi], OpenLow (lo, hi], OddIn (an odd whole number in [lo, hi]), AnyValue
// (any finite value; booleans are 0 or 1 by their type).
#pragma once

#include <string>
#include <vector>

namespace mvrp {

struct OptionRange {
  enum Kind { kAny, kClosed, kOpenLow, kOdd } kind = kAny;
  double lo = 0, hi = 0;
};
constexpr OptionRange AnyValue() { return {}; }
constexpr OptionRange Closed(double lo, double hi) { return {OptionRange::kClosed, lo, hi}; }
constexpr OptionRange OpenLow(double lo, double hi) { return {OptionRange::kOpenLow, lo, hi}; }
constexpr OptionRange OddIn(double lo, double hi) { return {OptionRange::kOdd, lo, hi}; }

// "%.10g" text of a number, for messages and tables.
std::string FormatNumber(double value);
// "" when value is in the range, else "KEY: expected LO to HI, got V" (closed),
// "KEY: expected > LO and <= HI, got V" (open below) or "KEY: expected an odd number, got V".
std::string CheckInRange(const char* key, double value, const OptionRange& range);
// "0.04 to 0.06", "> 0 and <= 10", "odd, 1 to 7", "any" (booleans: "0 or 1").
std::string RangeText(const OptionRange& range, bool boolean);

// The first field of `options` outside its declared range (declaration order), or "".
template <class Options>
std::string CheckFields(Options options) {
  std::string e;
  options.Visit([&](const char* key, auto& field, const OptionRange& range, const char*) {
    if (e.empty()) e = CheckInRange(key, static_cast<double>(field), range);
  });
  return e;
}

// One row of a key table.
struct OptionDoc {
  std::string key, default_value, range, meaning;
};
// The declared options of a default-constructed struct, keys with `prefix`.
template <class Options>
std::vector<OptionDoc> DescribeOptions(const std::string& prefix = "") {
  std::vector<OptionDoc> docs;
  Options options;
  options.Visit([&](const char* key, auto& field, const OptionRange& range, const char* meaning) {
    using T = std::decay_t<decltype(field)>;
    docs.push_back({prefix + key, FormatNumber(static_cast<double>(field)),
                    RangeText(range, std::is_same_v<T, bool>), meaning});
  });
  return docs;
}
// A Markdown table `| key | default | range | meaning |` of the rows.
std::string OptionsMarkdownTable(const std::vector<OptionDoc>& docs);

}  // namespace mvrp
