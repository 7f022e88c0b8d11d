#include "util/output.h"

#include <signal.h>
#include <unistd.h>

#include <fcntl.h>
#include <sys/wait.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <system_error>
#include <vector>

namespace mvrp {

namespace fs = std::filesystem;

namespace {
std::atomic<int> g_signal{0};
extern "C" void OnInterrupt(int sig) { g_signal = sig; }

std::string Hex32(std::uint32_t h) {
  char b[9];
  std::snprintf(b, sizeof b, "%08x", h);
  return b;
}

std::string TempName(const fs::path& target) {
  return (target.parent_path() /
          ("." + HiddenStem(target.filename().string()) + ".tmp-" + std::to_string(::getpid())))
      .string();
}

// Only the marker makes a directory an mvrp result (or the directory is empty): a file that an
// mvrp result also holds (truth.csv) says nothing about what else is in there.
// The marker must be a regular file itself, not a symbolic link to one (which anybody could plant
// in a foreign directory). A directory reached through a symbolic link is judged by its contents.
bool IsResultDir(const fs::path& d) {
  std::error_code ec;
  if (fs::is_empty(d, ec) && !ec) return true;
  const auto st = fs::symlink_status(d / kResultMarker, ec);
  return !ec && st.type() == fs::file_type::regular;
}

// "" when every directory of the tree at `d` lets its entries be removed, else the first that
// does not (for the message). access() is what the kernel will check (root passes it).
std::string FirstUnremovable(const fs::path& d) {
  if (::access(d.c_str(), W_OK | X_OK) != 0) return d.string();
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(d, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (it->is_directory(ec) && !it->is_symlink(ec) &&
        ::access(it->path().c_str(), W_OK | X_OK) != 0)
      return it->path().string();
  }
  return "";
}

// The pid in "<prefix><digits>[...]", or -1.
long PidAfter(const std::string& n, const std::string& prefix) {
  if (n.rfind(prefix, 0) != 0) return -1;
  size_t i = prefix.size(), j = i;
  while (j < n.size() && std::isdigit(static_cast<unsigned char>(n[j]))) ++j;
  if (j == i || j - i > 9) return -1;
  return std::stol(n.substr(i, j - i));
}

bool Dead(long pid) {
  return pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// Cleans up after runs that died writing `final_dir` (their process is gone): their staging
// directories are removed; an old result set aside by an interrupted replace is renamed back to
// `final_dir` when that is missing (and removed when the new result made it).
void RecoverDeadRuns(const fs::path& parent, const fs::path& final_dir) {
  const std::string stem = "." + HiddenStem(final_dir.filename().string());
  std::error_code ec;
  std::vector<fs::path> staging, old;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string n = e.path().filename().string();
    if (long pid = PidAfter(n, stem + ".partial-"); pid >= 0 && Dead(pid)) staging.push_back(e);
    if (long pid = PidAfter(n, stem + ".old-"); pid >= 0 && Dead(pid)) old.push_back(e);
  }
  for (const auto& p : old) {
    if (!fs::exists(final_dir, ec)) {
      fs::rename(p, final_dir, ec);
      if (!ec) {
        std::fprintf(stderr, "mvrp: %s: restored the previous result (a replace was interrupted)\n",
                     final_dir.string().c_str());
        continue;
      }
    }
    fs::remove_all(p, ec);
  }
  for (const auto& p : staging) fs::remove_all(p, ec);
}

// Atomically exchanges two directory entries; false where the file system cannot (then errno).
bool Exchange(const std::string& a, const std::string& b) {
  return ::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0;
}
}  // namespace

std::string HiddenStem(const std::string& name) {
  // 255-byte names: "." + stem + ".partial-" + a pid (up to 10) + ".set"-like tails fit in 64.
  if (name.size() <= 190) return name;
  std::uint32_t h = 2166136261u;  // FNV-1a
  for (unsigned char c : name) h = (h ^ c) * 16777619u;
  return name.substr(0, 160) + "~" + Hex32(h);
}

void InstallInterruptHandlers() {
  struct sigaction sa {};  // no SA_RESTART: a blocking wait returns EINTR and sees the flag
  sa.sa_handler = OnInterrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool Interrupted() { return g_signal != 0; }

int InterruptedExitStatus() { return 128 + (g_signal != 0 ? g_signal.load() : SIGINT); }

std::string RunChild(const std::vector<std::string>& argv) {
  if (Interrupted()) return "interrupted";
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return argv[0] + ": cannot run (" + std::strerror(errno) + ")";
  if (pid == 0) {
    // The child ignores SIGINT (a Ctrl-C reaches the whole process group: mvrp alone decides and
    // ends the child with SIGTERM, so a Python child never prints a KeyboardInterrupt traceback).
    ::signal(SIGINT, SIG_IGN);
    ::signal(SIGTERM, SIG_DFL);
    ::execv(args[0], args.data());
    const std::string e = argv[0] + ": cannot run (" + std::strerror(errno) + ")\n";
    if (::write(STDERR_FILENO, e.data(), e.size()) < 0) _exit(127);
    _exit(127);
  }
  int status = 0;
  bool forwarded = false;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return argv[0] + ": cannot wait for it (" + std::strerror(errno) + ")";
    if (Interrupted() && !forwarded) {
      ::kill(pid, SIGTERM);
      forwarded = true;
    }
  }
  if (Interrupted()) return "interrupted";
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  if (WIFSIGNALED(status))
    return argv[0] + ": killed by signal " + std::to_string(WTERMSIG(status));
  return argv[0] + ": exited with status " + std::to_string(WEXITSTATUS(status));
}

std::string WriteFileAtomic(const std::string& path, const std::string& data) {
  const fs::path target = fs::path(path).lexically_normal();
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return path + ": cannot write (directory " + dir.string() + " does not exist)";
  const std::string tmp = TempName(target);
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      return path + ": cannot write (" +
             (errno ? std::strerror(errno) : "permission denied or invalid path") + ")";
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

StreamFile::StreamFile(std::string path) : path_(std::move(path)) {
  const fs::path target = fs::path(path_).lexically_normal();
  tmp_ = TempName(target);
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (!file_) error_ = path_ + ": cannot write (" + std::strerror(errno) + ")";
}

StreamFile::~StreamFile() {
  if (file_) std::fclose(file_);
  if (!closed_) std::remove(tmp_.c_str());
}

void StreamFile::Append(const std::string& text) {
  buffer_ += text;
  if (buffer_.size() >= (1u << 20)) Flush();
}

void StreamFile::Flush() {
  if (file_ && error_.empty() && !buffer_.empty() &&
      std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
    error_ = path_ + ": write failed (disk full?)";
  buffer_.clear();
}

std::string StreamFile::Close() {
  Flush();
  if (file_ && std::fclose(file_) != 0 && error_.empty())
    error_ = path_ + ": write failed (disk full?)";
  file_ = nullptr;
  if (error_.empty()) {
    std::error_code ec;
    fs::rename(tmp_, fs::path(path_).lexically_normal(), ec);
    if (ec) error_ = path_ + ": cannot write (" + ec.message() + ")";
  }
  if (error_.empty()) closed_ = true;
  return error_;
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
  const fs::path parent = f.parent_path().empty() ? fs::path(".") : f.parent_path();
  if (fs::is_directory(parent, ec)) RecoverDeadRuns(parent, f);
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
    if (const std::string d = FirstUnremovable(f); !d.empty()) {
      error_ = final_ + ": cannot be replaced: " + d +
               " is read-only, so the old result could not be removed (make it writable or "
               "remove it yourself)";
      return;
    }
  }
  fs::create_directories(parent, ec);
  if (::access(parent.c_str(), W_OK | X_OK) != 0) {
    error_ = final_ + ": cannot write in " + parent.string() + " (" + std::strerror(errno) + ")";
    return;
  }
  stem_ = (parent / ("." + HiddenStem(f.filename().string()))).string();
  staging_ = stem_ + ".partial-" + std::to_string(::getpid());
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec) {
    error_ = final_ + ": cannot create output directory (" +
             (ec ? ec.message() : std::string("permission denied")) + ")";
    staging_.clear();
    return;
  }
  if (std::string e = WriteFileAtomic(Path(kResultMarker), "written by mvrp-sim\n"); !e.empty())
    error_ = e;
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
  if (Interrupted()) return "interrupted (nothing written)";
  std::error_code ec;
  if (!fs::exists(final_, ec)) {
    fs::rename(staging_, final_, ec);
    if (ec) return final_ + ": cannot move results into place (" + ec.message() + ")";
    committed_ = true;
    return "";
  }
  if (!force_ && !fs::is_empty(final_, ec))
    return final_ + ": appeared while writing; not replaced";
  // --force was checked when the run started; the directory may have been replaced since (by
  // another program, by hand): check again now, and once more after the exchange.
  const std::string foreign = final_ + ": changed while this run worked and is no longer an mvrp " +
                              "result (no " + kResultMarker + " file); not replaced, nothing " +
                              "written (remove it yourself to write there)";
  if (!fs::is_directory(final_, ec) || !IsResultDir(final_)) return foreign;
  // Replace: one atomic exchange, after which the staging name holds the old result.
  std::string old = staging_;
  if (Exchange(staging_, final_)) {
    if (!IsResultDir(staging_)) {  // swapped in between the check and the exchange: undo
      if (!Exchange(staging_, final_))
        return final_ + ": changed while this run worked; the directory that was there is now " +
               staging_ + " (move it back yourself)";
      return foreign;
    }
  } else {
    // No exchange on this file system: set the old one aside under a name the next run restores.
    old = stem_ + ".old-" + std::to_string(::getpid());
    fs::remove_all(old, ec);
    fs::rename(final_, old, ec);
    if (ec) return final_ + ": cannot replace (" + ec.message() + ")";
    if (!IsResultDir(old)) {
      std::error_code restore;
      fs::rename(old, final_, restore);
      return restore ? final_ +
                           ": changed while this run worked; the directory that was there is "
                           "now " +
                           old + " (move it back yourself)"
                     : foreign;
    }
    fs::rename(staging_, final_, ec);
    if (ec) {
      std::error_code restore;
      fs::rename(old, final_, restore);
      return final_ + ": cannot move results into place (" + ec.message() + ")" +
             (restore ? "; the previous result is in " + old : "");
    }
  }
  committed_ = true;
  fs::remove_all(old, ec);
  if (ec || fs::exists(old))
    return final_ +
           ": the new result is in place, but the previous one could not be removed from " + old +
           " (" + (ec ? ec.message() : std::string("not empty")) + ")";
  return "";
}

}  // namespace mvrp
