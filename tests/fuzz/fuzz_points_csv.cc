// libFuzzer target: the external points CSV reader of `mvrp estimate` (mvrp::ReadPointsCsv),
// for a scene of 100 frames. Any input must give points within the stated bounds or a one-line
// error naming the file and line, never a crash, a leak, a hang or a huge allocation.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "sim/pipeline/external.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string path = mvrp_fuzz::TempDir() + "/points.csv";
  mvrp_fuzz::WriteFile(path, data, size);
  std::map<int, std::vector<mvrp::ExternalPoint>> points;
  bool has_score = false;
  const std::string err = mvrp::ReadPointsCsv(path, 100, &points, &has_score);
  if (err.empty()) {
    for (const auto& [frame, pts] : points) {
      if (frame < 0 || frame >= 100 || pts.empty() ||
          pts.size() > static_cast<size_t>(mvrp::kMaxExternalPointsPerFrame))
        std::abort();
      for (const auto& p : pts)
        if (!p.uv.allFinite() || !std::isfinite(p.score) || (p.sigma_u > 0) != (p.sigma_v > 0) ||
            p.sigma_u < 0 || p.sigma_u > 1000 || p.sigma_v > 1000)
          std::abort();
    }
  } else if (err.find('\n') != std::string::npos || err.rfind(path, 0) != 0) {
    std::abort();
  }
  unlink(path.c_str());
  return 0;
}
