// Test helpers for comparing sweep outputs.
#pragma once

#include <sstream>
#include <string>

namespace mvrp {

// frames.csv without the three timing columns (measurements, not results; the last three).
inline std::string WithoutTimings(const std::string& csv) {
  std::stringstream in(csv), out;
  std::string line;
  while (std::getline(in, line)) {
    for (int k = 0; k < 3; ++k) line = line.substr(0, line.rfind(','));
    out << line << "\n";
  }
  return out.str();
}

}  // namespace mvrp
