// Option binding shared by the detectors (vision/detector.h): every options struct declares each
// field once in its Visit member (key, field, range, meaning: util/options.h); these helpers set
// the fields from a DetectorParams map (the scene file's `detectors:` entry) and read them back;
// Check() is CheckFields of the same declaration.
//
// Field types: double (any finite value), int (a whole number), bool (0 or 1). An options struct's
// Check() returns "" or "KEY: expected ..., got ..." so that the offending key can be reported.
#pragma once

#include <cmath>
#include <string>
#include <type_traits>

#include "util/options.h"
#include "vision/detector.h"

namespace mvrp {

namespace internal {
std::string SetField(double value, double* field);
std::string SetField(double value, int* field);
std::string SetField(double value, bool* field);
// Splits "KEY: message" into key and message; returns false when there is no "KEY: " prefix.
bool SplitKeyedError(const std::string& text, std::string* key, std::string* message);
}  // namespace internal

// The keys of an options struct, comma separated, in declaration order.
template <class Options>
std::string ParamKeys(Options opts, const std::string& prefix = "") {
  std::string keys;
  opts.Visit([&](const char* key, auto&, auto&&...) {
    keys += (keys.empty() ? "" : ", ") + prefix + key;
  });
  return keys;
}

// Every field of an options struct as a DetectorParams map (booleans as 0/1).
template <class Options>
DetectorParams ToParams(Options opts, const std::string& prefix = "") {
  DetectorParams params;
  opts.Visit([&](const char* key, auto& field, auto&&...) {
    params[prefix + key] = static_cast<double>(field);
  });
  return params;
}

// Sets the fields of *opts named in params (each key may carry `prefix`), then runs opts->Check().
// Returns "" or "expected ..., got ..." with *bad_key set to the offending key (with its prefix).
template <class Options>
std::string ApplyParams(const DetectorParams& params, Options* opts, std::string* bad_key,
                        const std::string& prefix = "") {
  for (const auto& kv : params) {
    const auto& key = kv.first;  // not a structured binding: Clang 14 cannot capture one
    const auto& value = kv.second;
    bool found = false;
    std::string error;
    opts->Visit([&](const char* field_key, auto& field, auto&&...) {
      if (found || key != prefix + field_key) return;
      found = true;
      error = internal::SetField(value, &field);
    });
    if (!found) {
      *bad_key = key;
      return "expected one of " + ParamKeys(*opts, prefix) + ", got unknown key \"" + key + "\"";
    }
    if (!error.empty()) {
      *bad_key = key;
      return error;
    }
  }
  std::string check = opts->Check();
  if (check.empty()) return "";
  std::string key, message;
  if (internal::SplitKeyedError(check, &key, &message)) {
    *bad_key = prefix + key;
    return message;
  }
  *bad_key = "";
  return check;
}

}  // namespace mvrp
