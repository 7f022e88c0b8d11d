#include "vision/params.h"

#include <cctype>
#include <climits>
#include <cstdio>

namespace mvrp {

namespace internal {

std::string SetField(double value, double* field) {
  if (!std::isfinite(value)) return "expected a finite number, got " + FormatNumber(value);
  *field = value;
  return "";
}

std::string SetField(double value, int* field) {
  if (!std::isfinite(value) || value != std::floor(value) || value < INT_MIN || value > INT_MAX)
    return "expected an integer, got " + FormatNumber(value);
  *field = static_cast<int>(value);
  return "";
}

std::string SetField(double value, bool* field) {
  if (value != 0 && value != 1) return "expected 0 or 1, got " + FormatNumber(value);
  *field = value == 1;
  return "";
}

bool SplitKeyedError(const std::string& text, std::string* key, std::string* message) {
  size_t colon = text.find(": ");
  if (colon == std::string::npos || colon == 0) return false;
  for (size_t i = 0; i < colon; ++i) {
    char c = text[i];
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  *key = text.substr(0, colon);
  *message = text.substr(colon + 2);
  return true;
}

}  // namespace internal
}  // namespace mvrp
