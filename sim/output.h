// Writing results without ever leaving a file that looks complete: single files are written to a
// temporary name beside the target and renamed; whole output directories are filled under a
// staging name (".NAME.partial-PID") and renamed into place when everything is written.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace mvrp {

// Writes `data` to `path` atomically. "" on success, else a one-line error naming the path.
std::string WriteFileAtomic(const std::string& path, const std::string& data);
// Encodes an image by the path's extension (PNG) and writes it atomically.
std::string WriteImageAtomic(const std::string& path, const cv::Mat& image);

class StagedDir {
 public:
  // Prepares to write directory `final_dir`. An existing non-empty directory is refused unless
  // `force` (then it is replaced on Commit). Check error() after construction.
  StagedDir(const std::string& final_dir, bool force);
  ~StagedDir();  // removes the staging directory unless committed
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;

  const std::string& error() const { return error_; }
  // Path of a file inside the staging directory.
  std::string Path(const std::string& name) const;
  // Renames the staging directory to the final one. "" on success.
  std::string Commit();

 private:
  std::string final_, staging_, error_;
  bool force_ = false, committed_ = false;
};

}  // namespace mvrp
