#include "util/options.h"

#include <cmath>
#include <cstdio>

#include "util/format.h"

namespace mvrp {

std::string FormatNumber(double value) { return Format("%.10g", value); }

std::string CheckInRange(const char* key, double value, const OptionRange& r) {
  const std::string k(key);
  switch (r.kind) {
    case OptionRange::kAny:
      return "";
    case OptionRange::kClosed:
    case OptionRange::kOdd:
      if (!(value >= r.lo && value <= r.hi))
        return k + ": expected " + FormatNumber(r.lo) + " to " + FormatNumber(r.hi) + ", got " +
               FormatNumber(value);
      if (r.kind == OptionRange::kOdd && std::fmod(value, 2.0) != 1.0)
        return k + ": expected an odd number, got " + FormatNumber(value);
      return "";
    case OptionRange::kOpenLow:
      if (value > r.lo && value <= r.hi) return "";
      return k + ": expected > " + FormatNumber(r.lo) + " and <= " + FormatNumber(r.hi) + ", got " +
             FormatNumber(value);
  }
  return "";
}

std::string RangeText(const OptionRange& r, bool boolean) {
  switch (r.kind) {
    case OptionRange::kAny:
      return boolean ? "0 or 1" : "any";
    case OptionRange::kClosed:
      return FormatNumber(r.lo) + " to " + FormatNumber(r.hi);
    case OptionRange::kOdd:
      return "odd, " + FormatNumber(r.lo) + " to " + FormatNumber(r.hi);
    case OptionRange::kOpenLow:
      return "> " + FormatNumber(r.lo) + " and <= " + FormatNumber(r.hi);
  }
  return "";
}

std::string OptionsMarkdownTable(const std::vector<OptionDoc>& docs) {
  std::string out = "| key | default | range | meaning |\n|---|---|---|---|\n";
  for (const auto& d : docs)
    out += "| `" + d.key + "` | " + d.default_value + " | " + d.range + " | " + d.meaning + " |\n";
  return out;
}

}  // namespace mvrp
