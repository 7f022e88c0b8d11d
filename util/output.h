// Writing results without ever leaving a file that looks complete: single files are written to a
// temporary name beside the target and renamed; whole output directories are filled under a
// staging name (".NAME.partial-PID") and renamed into place when everything is written. Every
// result directory holds a marker file (kResultMarker); --force replaces only a directory that
// is empty or holds the marker (a regular file, not a symbolic link), so it never deletes anything
// mvrp did not write. The marker is checked when the run starts and again when it commits (a
// directory replaced meanwhile by a foreign one is left alone and the run fails).
//
// Replacing (--force) swaps the new directory and the old one in one atomic rename
// (renameat2 RENAME_EXCHANGE), so at every moment DIR is either the old or the new result. Where
// the file system cannot exchange, the old result is first renamed to ".NAME.old-PID"; a run killed
// between the two renames leaves it there and the next run renames it back to DIR.
//
// SIGINT and SIGTERM set a flag (Interrupted()) that the long loops check, so an interrupted run
// cleans up after itself and exits with 128 + the signal's number.
#pragma once

#include <cstdio>

#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

namespace mvrp {

constexpr const char* kResultMarker = ".mvrp-result";

// Installs the SIGINT/SIGTERM handlers (the command-line tools call it once at start-up).
void InstallInterruptHandlers();
// True once SIGINT or SIGTERM arrived.
bool Interrupted();
// The exit status of an interrupted run: 128 + the signal (130 for SIGINT, 143 for SIGTERM).
int InterruptedExitStatus();

// The name used for the hidden staging and temporary names of `name`: `name` itself, or, when it
// is too long to take a suffix within the 255-byte name limit, its first 160 bytes, "~" and a hash
// of the whole (scripts/sweeplib.py computes the same).
std::string HiddenStem(const std::string& name);

// Runs argv[0] (a path) with the arguments and waits for it. The child ignores SIGINT; when this
// process is interrupted (SIGINT to the group, or SIGINT/SIGTERM to this process alone) the child
// is ended with SIGTERM. "" when it exited 0, else a one-line error ("interrupted" when
// Interrupted()).
std::string RunChild(const std::vector<std::string>& argv);

// Writes `data` to `path` atomically. "" on success, else a one-line error naming the path.
std::string WriteFileAtomic(const std::string& path, const std::string& data);
// Encodes an image by the path's extension (PNG) and writes it atomically.
std::string WriteImageAtomic(const std::string& path, const cv::Mat& image);
// Encodes an image by the path's extension; "" or the error.
std::string EncodeImage(const std::string& path, const cv::Mat& image, std::string* bytes);
// Writes several files as one: all go to temporary names first and are renamed only when every
// one was written; on failure none of the targets is touched.
std::string WriteFilesAtomic(const std::vector<std::pair<std::string, std::string>>& files);

// A file written as it goes (a long run's frames.csv): appended text is buffered and written in
// large pieces to a temporary name beside `path`, which Close renames to `path`. An error (disk
// full) is kept and returned by Close, which then removes the temporary file; a StreamFile
// destroyed without Close removes it too.
class StreamFile {
 public:
  explicit StreamFile(std::string path);
  ~StreamFile();
  StreamFile(const StreamFile&) = delete;
  StreamFile& operator=(const StreamFile&) = delete;
  void Append(const std::string& text);
  // "" or a one-line error naming the path.
  std::string Close();
  const std::string& path() const { return path_; }

 private:
  void Flush();
  std::string path_, tmp_, buffer_, error_;
  std::FILE* file_ = nullptr;
  bool closed_ = false;
};

class StagedDir {
 public:
  // Prepares to write directory `final_dir`. An existing non-empty directory is refused unless
  // `force` and it is an mvrp result (then it is replaced on Commit). Check error() after
  // construction. Staging directories of earlier runs that died (their process is gone) are
  // removed.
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
  std::string final_, stem_, staging_, error_;  // stem_: parent/.NAME
  bool force_ = false, committed_ = false;
};

}  // namespace mvrp
