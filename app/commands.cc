#include "app/commands.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "sim/scene/frame_cost.h"
#include "sim/scene/scene.h"
#include "util/output.h"

namespace mvrp {

bool LoadSceneOrReport(const std::string& path, const std::vector<std::string>& overrides,
                       Scene* scene) {
  const std::string err = LoadScene(path.empty() ? DefaultScenePath() : path, scene, overrides);
  if (!err.empty()) std::cerr << "mvrp: " << err << "\n";
  return err.empty();
}

int CheckFrameCost(const char* cmd, const Scene& scene) {
  if (std::string e = CheckFrameCostFits(scene); !e.empty()) return ReportBadInput(cmd, e);
  if (std::string w = FrameCostWarning(scene); !w.empty())
    std::cerr << "mvrp " << cmd << ": warning: " << w << "\n";
  return 0;
}

int ReportBadInput(const char* cmd, const std::string& err) {
  std::cerr << "mvrp " << cmd << ": " << OneLine(err) << "\n";
  return kExitBadInput;
}

int ReportRunFailure(const char* cmd, const std::string& err) {
  std::cerr << "mvrp " << cmd << ": " << OneLine(err) << "\n";
  return Interrupted() ? InterruptedExitStatus() : kExitFailure;
}

std::string JoinedCommandLine(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

std::function<void(int, int)> ProgressPrinter(const char* cmd, bool quiet) {
  if (quiet) return {};
  const auto start = std::chrono::steady_clock::now();
  const bool tty = isatty(STDERR_FILENO);
  return [cmd, start, tty](int done, int total) {
    const double el = SecondsSince(start);
    const double eta = done > 0 ? el / done * (total - done) : 0;
    if (tty || done == total || done % 10 == 0) {
      std::fprintf(stderr, "%s%s: frame %d of %d, elapsed %.1f s, ETA %.1f s%s", tty ? "\r" : "",
                   cmd, done, total, el, eta, tty && done < total ? "" : "\n");
      std::fflush(stderr);
    }
  };
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace mvrp
