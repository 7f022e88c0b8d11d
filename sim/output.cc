#include "sim/output.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <system_error>
#include <vector>

namespace mvrp {

namespace fs = std::filesystem;

namespace {
std::string TempName(const fs::path& target) {
  return (target.parent_path() /
          ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid())))
      .string();
}
}  // namespace

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void OnInterrupt(int) { g_interrupted = true; }

// An mvrp result (or nothing): the marker, or an output written before markers existed.
bool IsResultDir(const fs::path& d) {
  std::error_code ec;
  if (fs::is_empty(d, ec)) return true;
  for (const char* f : {kResultMarker, "truth.csv", "monte_carlo.csv", "param_sweep.csv"})
    if (fs::exists(d / f, ec)) return true;
  return false;
}

// Removes ".NAME.partial-PID" directories beside `target` whose process no longer exists.
void RemoveDeadStaging(const fs::path& parent, const std::string& name) {
  const std::string prefix = "." + name + ".partial-";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(prefix, 0) != 0) continue;
    std::string pid_text = n.substr(prefix.size());
    if (const auto dot = pid_text.find('.'); dot != std::string::npos) pid_text.resize(dot);
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::stol(pid_text);
    if (pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
      fs::remove_all(e.path(), ec);
  }
}
}  // namespace

void InstallInterruptHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnInterrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool Interrupted() { return g_interrupted; }

std::string WriteFileAtomic(const std::string& path, const std::string& data) {
  const fs::path target = fs::path(path).lexically_normal();
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return path + ": cannot write (directory " + dir.string() + " does not exist)";
  const std::string tmp = TempName(target);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return path + ": cannot write (permission denied or invalid path)";
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      return path + ": write failed (disk full?)";
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return path + ": cannot write (" + ec.message() + ")";
  }
  return "";
}

std::string EncodeImage(const std::string& path, const cv::Mat& image, std::string* bytes) {
  std::vector<uchar> buf;
  const std::string ext = fs::path(path).extension().string();
  try {
    if (!cv::imencode(ext.empty() ? ".png" : ext, image, buf))
      return path + ": cannot encode image";
  } catch (const cv::Exception&) {
    return path + ": cannot encode an image as '" + ext + "' (use .png)";
  }
  bytes->assign(buf.begin(), buf.end());
  return "";
}

std::string WriteImageAtomic(const std::string& path, const cv::Mat& image) {
  std::string bytes;
  if (std::string e = EncodeImage(path, image, &bytes); !e.empty()) return e;
  return WriteFileAtomic(path, bytes);
}

std::string WriteFilesAtomic(const std::vector<std::pair<std::string, std::string>>& files) {
  // Each file to "<name>.set-PID" (atomically), then all renamed onto their targets.
  std::vector<std::string> temps;
  std::error_code ec;
  auto cleanup = [&] {
    for (const auto& t : temps) fs::remove(t, ec);
  };
  for (const auto& [path, data] : files) {
    const std::string tmp = TempName(fs::path(path).lexically_normal()) + ".set";
    if (std::string e = WriteFileAtomic(tmp, data); !e.empty()) {
      cleanup();
      return path + e.substr(tmp.size());
    }
    temps.push_back(tmp);
  }
  for (size_t i = 0; i < files.size(); ++i) {
    fs::rename(temps[i], files[i].first, ec);
    if (ec) {
      cleanup();
      return files[i].first + ": cannot write (" + ec.message() + ")";
    }
  }
  return "";
}

StagedDir::StagedDir(const std::string& final_dir, bool force) : force_(force) {
  fs::path f = fs::path(final_dir).lexically_normal();
  if (f.filename().empty()) f = f.parent_path();
  final_ = f.string();
  std::error_code ec;
  // Never replace the working directory or one of its parents (".", "..", "/", ...).
  const fs::path target = fs::weakly_canonical(fs::absolute(f, ec), ec);
  if (ec) {
    error_ = final_ + ": cannot resolve the output path (" + ec.message() + ")";
    return;
  }
  const fs::path cwd = fs::current_path(ec);
  if (final_.empty() || f.filename() == "." || f.filename() == ".." ||
      target == target.root_path() ||
      (!target.empty() &&
       std::mismatch(target.begin(), target.end(), cwd.begin(), cwd.end()).first == target.end())) {
    error_ = (final_.empty() ? std::string("''") : final_) +
             ": refusing to write results over the working directory or one of its parents";
    return;
  }
  if (fs::exists(f, ec) && !fs::is_directory(f, ec)) {
    error_ = final_ + ": exists and is not a directory";
    return;
  }
  if (fs::is_directory(f, ec) && !fs::is_empty(f, ec)) {
    if (!force) {
      error_ = final_ + ": exists and is not empty (use --force to replace it)";
      return;
    }
    if (!IsResultDir(f)) {
      error_ = final_ + ": exists and is not an mvrp result (no " + kResultMarker +
               "); --force replaces only mvrp results: remove it yourself";
      return;
    }
  }
  const fs::path parent = f.parent_path().empty() ? fs::path(".") : f.parent_path();
  fs::create_directories(parent, ec);
  RemoveDeadStaging(parent, f.filename().string());
  staging_ =
      (parent / ("." + f.filename().string() + ".partial-" + std::to_string(::getpid()))).string();
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec) {
    error_ = final_ + ": cannot create output directory (" +
             (ec ? ec.message() : std::string("permission denied")) + ")";
    staging_.clear();
    return;
  }
  std::ofstream(fs::path(staging_) / kResultMarker) << "written by mvrp-sim\n";
}

StagedDir::~StagedDir() {
  if (!committed_ && !staging_.empty()) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

std::string StagedDir::Path(const std::string& name) const {
  return (fs::path(staging_) / name).string();
}

std::string StagedDir::Commit() {
  if (!error_.empty()) return error_;
  std::error_code ec;
  // An old directory is moved aside first and deleted only once the new one is in place.
  std::string old;
  if (fs::exists(final_, ec)) {
    if (!force_ && !fs::is_empty(final_, ec))
      return final_ + ": appeared while writing; not replaced";
    old = staging_ + ".old";
    fs::remove_all(old, ec);
    fs::rename(final_, old, ec);
    if (ec) return final_ + ": cannot replace (" + ec.message() + ")";
  }
  fs::rename(staging_, final_, ec);
  if (ec) {
    std::error_code restore;
    if (!old.empty()) fs::rename(old, final_, restore);
    return final_ + ": cannot move results into place (" + ec.message() + ")" +
           (restore ? "; the previous result is in " + old : "");
  }
  if (!old.empty()) fs::remove_all(old, ec);
  committed_ = true;
  return "";
}

}  // namespace mvrp
