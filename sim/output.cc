#include "sim/output.h"

#include <unistd.h>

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

std::string WriteImageAtomic(const std::string& path, const cv::Mat& image) {
  std::vector<uchar> buf;
  const std::string ext = fs::path(path).extension().string();
  try {
    if (!cv::imencode(ext.empty() ? ".png" : ext, image, buf))
      return path + ": cannot encode image";
  } catch (const cv::Exception&) {
    return path + ": cannot encode an image as '" + ext + "' (use .png)";
  }
  return WriteFileAtomic(path, std::string(buf.begin(), buf.end()));
}

StagedDir::StagedDir(const std::string& final_dir, bool force) : force_(force) {
  fs::path f = fs::path(final_dir).lexically_normal();
  if (f.filename().empty()) f = f.parent_path();
  final_ = f.string();
  std::error_code ec;
  // Never replace the working directory or one of its parents (".", "..", "/", ...).
  const fs::path target = fs::weakly_canonical(fs::absolute(f, ec), ec);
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
  if (fs::is_directory(f, ec) && !fs::is_empty(f, ec) && !force) {
    error_ = final_ + ": exists and is not empty (use --force to replace it)";
    return;
  }
  const fs::path parent = f.parent_path().empty() ? fs::path(".") : f.parent_path();
  fs::create_directories(parent, ec);
  staging_ =
      (parent / ("." + f.filename().string() + ".partial-" + std::to_string(::getpid()))).string();
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec) {
    error_ = final_ + ": cannot create output directory (" +
             (ec ? ec.message() : std::string("permission denied")) + ")";
    staging_.clear();
  }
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
    std::error_code ignored;
    if (!old.empty()) fs::rename(old, final_, ignored);
    return final_ + ": cannot move results into place (" + ec.message() + ")";
  }
  if (!old.empty()) fs::remove_all(old, ec);
  committed_ = true;
  return "";
}

}  // namespace mvrp
