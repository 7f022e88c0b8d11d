// Test helpers for comparing sweep outputs.
#pragma once

#include <sstream>
#include <string>

namespace mvrp {

// frames.csv without its four timing columns (measurements, not results; the last four:
// t_fe_ms, t_match_ms, t_lm_ms, t_acq_ms).
inline std::string WithoutTimings(const std::string& csv) {
  std::stringstream in(csv), out;
  std::string line;
  while (std::getline(in, line)) {
    for (int k = 0; k < 4; ++k) line = line.substr(0, line.rfind(','));
    out << line << "\n";
  }
  return out.str();
}

}  // namespace mvrp
