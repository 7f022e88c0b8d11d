// The estimator's option declarations (MvrpOptions::Visit, IntegrityOptions::Visit,
// AcquisitionOptions::Visit: key, field, lower bound, whether it is included, upper bound,
// meaning) turned into the setter by key, the resolved values and the docs' rows, once for every
// options struct. Internal to estimator/ (its .cc files): util/options.h is a private dependency.
#pragma once

#include <map>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "estimator/integrity.h"
#include "util/options.h"

namespace mvrp {

// Sets the declared field `key` to `value`: "" or "expected ..., got ..." (*o unchanged on error);
// an unknown key lists the declared ones after `extra_keys` (keys handled elsewhere, e.g. method).
template <class Options>
std::string SetDeclaredOption(Options* o, const std::string& key, double value,
                              const std::string& extra_keys = "") {
  bool found = false;
  std::string e;
  Options::Visit(*o,
                 [&](const char* k, auto& field, double lo, bool lo_in, double hi, const char*) {
                   using T = std::decay_t<decltype(field)>;
                   if (found || key != k) return;
                   found = true;
                   e = CheckOptionValue(k, value, lo, lo_in, hi, !std::is_floating_point_v<T>);
                   if (e.empty()) field = static_cast<T>(value);
                 });
  if (found) return e;
  std::ostringstream u;
  u << "expected one of" << (extra_keys.empty() ? "" : " " + extra_keys);
  Options::Visit(*o, [&](const char* k, auto&&...) { u << " " << k; });
  u << ", got '" << key << "'";
  return u.str();
}

// Every declared value by key.
template <class Options>
std::map<std::string, double> DeclaredOptionValues(const Options& o) {
  std::map<std::string, double> values;
  Options::Visit(o, [&](const char* k, const auto& field, auto&&...) {
    values[k] = static_cast<double>(field);
  });
  return values;
}

// The docs' rows of the declared options of a default-constructed struct, keys with `prefix`.
template <class Options>
void AppendDeclaredOptionDocs(const std::string& prefix, std::vector<OptionDoc>* docs) {
  const Options o;
  Options::Visit(o, [&](const char* key, const auto& field, double lo, bool lo_in, double hi,
                        const char* meaning) {
    std::string range = (lo_in ? ">= " : "> ") + FormatNumber(lo);
    if (hi < 1e300) range += " and <= " + FormatNumber(hi);
    if (!std::is_floating_point_v<std::decay_t<decltype(field)>>) range += ", whole";
    docs->push_back({prefix + key, FormatNumber(static_cast<double>(field)), range, meaning});
  });
}

}  // namespace mvrp
