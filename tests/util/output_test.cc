// Atomic files and staged output directories: nothing that looks complete is left on failure, and
// --force never destroys the old result before the new one is in place.
#include "util/output.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

namespace mvrp {
namespace {

namespace fs = std::filesystem;

class Output : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mvrp_output_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> Entries(const fs::path& d) const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(d)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
  static std::string Read(const fs::path& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  fs::path dir_;
};

TEST_F(Output, AtomicFileWritesOnlyTheTarget) {
  ASSERT_EQ(WriteFileAtomic((dir_ / "a.txt").string(), "hello"), "");
  EXPECT_EQ(Read(dir_ / "a.txt"), "hello");
  ASSERT_EQ(WriteFileAtomic((dir_ / "a.txt").string(), "again"), "");
  EXPECT_EQ(Read(dir_ / "a.txt"), "again");
  EXPECT_EQ(Entries(dir_), std::vector<std::string>{"a.txt"}) << "no temporary left";
  const std::string e = WriteFileAtomic((dir_ / "no" / "b.txt").string(), "x");
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
}

TEST_F(Output, ImagesByExtension) {
  cv::Mat m(4, 5, CV_8UC3, cv::Scalar(1, 2, 3));
  ASSERT_EQ(WriteImageAtomic((dir_ / "i.png").string(), m), "");
  const cv::Mat back = cv::imread((dir_ / "i.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.size(), m.size());
  EXPECT_EQ(back.at<cv::Vec3b>(2, 3), cv::Vec3b(1, 2, 3));
  EXPECT_NE(WriteImageAtomic((dir_ / "i.nope").string(), m), "");
  EXPECT_FALSE(fs::exists(dir_ / "i.nope"));
}

TEST_F(Output, StagedDirAppearsOnlyOnCommit) {
  const fs::path out = dir_ / "run";
  {
    StagedDir s(out.string(), false);
    ASSERT_EQ(s.error(), "");
    ASSERT_EQ(WriteFileAtomic(s.Path("f.csv"), "1\n"), "");
    EXPECT_FALSE(fs::exists(out)) << "nothing that looks complete before Commit";
  }  // dropped without Commit: a failed run
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(Entries(dir_).empty()) << "the staging directory is removed";
  StagedDir s(out.string(), false);
  ASSERT_EQ(WriteFileAtomic(s.Path("f.csv"), "2\n"), "");
  ASSERT_EQ(s.Commit(), "");
  EXPECT_EQ(Read(out / "f.csv"), "2\n");
  EXPECT_EQ(Entries(dir_), std::vector<std::string>{"run"});
}

TEST_F(Output, ExistingDirectoryNeedsForceAndIsReplacedWhole) {
  const fs::path out = dir_ / "run";
  fs::create_directories(out);
  std::ofstream(out / "old.csv") << "old";
  std::ofstream(out / kResultMarker) << "an earlier mvrp result";
  StagedDir refused(out.string(), false);
  EXPECT_NE(refused.error().find("exists and is not empty (use --force"), std::string::npos);
  StagedDir forced(out.string(), true);
  ASSERT_EQ(forced.error(), "");
  ASSERT_EQ(WriteFileAtomic(forced.Path("new.csv"), "new"), "");
  EXPECT_TRUE(fs::exists(out / "old.csv")) << "the old result stays until the new one is complete";
  ASSERT_EQ(forced.Commit(), "");
  EXPECT_EQ(Entries(out), (std::vector<std::string>{kResultMarker, "new.csv"}));
  EXPECT_EQ(Entries(dir_), std::vector<std::string>{"run"}) << "no old copy left aside";
}

TEST_F(Output, ForceNeverReplacesADirectoryMvrpDidNotWrite) {
  const fs::path out = dir_ / "mine";
  fs::create_directories(out);
  std::ofstream(out / "thesis.tex") << "precious";
  StagedDir s(out.string(), true);
  EXPECT_NE(s.error().find("is not an mvrp result"), std::string::npos) << s.error();
  EXPECT_TRUE(fs::exists(out / "thesis.tex"));
}

// Issue 10.1: a file an mvrp result also holds (truth.csv, monte_carlo.csv) does not make a
// directory one; only the marker does.
TEST_F(Output, OnlyTheMarkerMakesADirectoryReplaceable) {
  const fs::path out = dir_ / "d";
  fs::create_directories(out / "raw");
  std::ofstream(out / "truth.csv") << "a";
  std::ofstream(out / "monte_carlo.csv") << "a";
  std::ofstream(out / "thesis.tex") << "b";
  StagedDir s(out.string(), true);
  EXPECT_NE(s.error().find("is not an mvrp result"), std::string::npos) << s.error();
  EXPECT_TRUE(fs::exists(out / "thesis.tex"));
  EXPECT_TRUE(fs::exists(out / "raw"));
}

// Issue 10.4: a replace killed between its two renames (the file system could not exchange)
// leaves the old result under .NAME.old-PID; the next run puts it back instead of deleting it.
TEST_F(Output, AnInterruptedReplaceIsRestoredByTheNextRun) {
  const fs::path old = dir_ / ".run.old-999999999";
  fs::create_directories(old);
  std::ofstream(old / kResultMarker) << "x";
  std::ofstream(old / "frames.csv") << "the old result";
  fs::create_directories(dir_ / ".run.partial-999999999");  // the new one, incomplete
  StagedDir s((dir_ / "run").string(), false);
  EXPECT_NE(s.error().find("exists and is not empty"), std::string::npos) << s.error();
  EXPECT_EQ(Read(dir_ / "run" / "frames.csv"), "the old result");
  EXPECT_EQ(Entries(dir_), std::vector<std::string>{"run"});
  // When the new result did make it into place, the set-aside old one is removed.
  fs::create_directories(old);
  StagedDir again((dir_ / "run").string(), true);
  ASSERT_EQ(again.error(), "");
  EXPECT_FALSE(fs::exists(old));
  EXPECT_EQ(Read(dir_ / "run" / "frames.csv"), "the old result");
}

// Issue 10.4: the replace is one exchange: no moment without a result, nothing left aside.
TEST_F(Output, ReplaceIsAnExchange) {
  const fs::path out = dir_ / "run";
  for (const char* content : {"first", "second", "third"}) {
    StagedDir s(out.string(), true);
    ASSERT_EQ(s.error(), "");
    ASSERT_EQ(WriteFileAtomic(s.Path("f.csv"), content), "");
    ASSERT_EQ(s.Commit(), "");
    EXPECT_EQ(Read(out / "f.csv"), content);
    EXPECT_EQ(Entries(dir_), std::vector<std::string>{"run"});
  }
}

// Issue 10.15: a 250-byte name still gets its staging directory (the suffix would overflow the
// 255-byte name limit).
TEST_F(Output, LongNamesFitTheNameLimit) {
  const std::string name(250, 'n');
  StagedDir s((dir_ / name).string(), false);
  ASSERT_EQ(s.error(), "");
  ASSERT_EQ(WriteFileAtomic(s.Path("f.csv"), "1"), "");
  ASSERT_EQ(s.Commit(), "");
  EXPECT_EQ(Read(dir_ / name / "f.csv"), "1");
  EXPECT_LE(HiddenStem(name).size(), 190u);
  EXPECT_NE(HiddenStem(name), HiddenStem(std::string(249, 'n') + "m")) << "hash of the whole name";
  EXPECT_EQ(HiddenStem("short"), "short");
  EXPECT_EQ(WriteFileAtomic((dir_ / (name + ".txt")).string(), "x"), "");
}

TEST_F(Output, StagingOfADeadRunIsRemovedOthersAreKept) {
  // A pid that cannot exist (above pid_max) stands for a run that was killed.
  fs::create_directories(dir_ / ".run.partial-999999999");
  fs::create_directories(dir_ / ".run.partial-999999999.old");
  fs::create_directories(dir_ / (".run.partial-" + std::to_string(::getppid())));  // alive
  fs::create_directories(dir_ / ".other.partial-999999999");
  StagedDir s((dir_ / "run").string(), false);
  ASSERT_EQ(s.error(), "");
  const auto e = Entries(dir_);
  EXPECT_EQ(std::count(e.begin(), e.end(), ".run.partial-999999999"), 0);
  EXPECT_EQ(std::count(e.begin(), e.end(), ".run.partial-999999999.old"), 0);
  EXPECT_EQ(std::count(e.begin(), e.end(), ".run.partial-" + std::to_string(::getppid())), 1);
  EXPECT_EQ(std::count(e.begin(), e.end(), ".other.partial-999999999"), 1) << "another result's";
}

TEST_F(Output, SeveralFilesAreWrittenAsOne) {
  std::ofstream(dir_ / "a.txt") << "old a";
  ASSERT_EQ(
      WriteFilesAtomic({{(dir_ / "a.txt").string(), "new a"}, {(dir_ / "b.txt").string(), "b"}}),
      "");
  EXPECT_EQ(Read(dir_ / "a.txt"), "new a");
  EXPECT_EQ(Read(dir_ / "b.txt"), "b");
  // The second target cannot be written: the first keeps its old content.
  const std::string e = WriteFilesAtomic(
      {{(dir_ / "a.txt").string(), "newer a"}, {(dir_ / "no" / "c.txt").string(), "c"}});
  EXPECT_NE(e.find("c.txt"), std::string::npos) << e;
  EXPECT_EQ(Read(dir_ / "a.txt"), "new a");
  EXPECT_EQ(Entries(dir_), (std::vector<std::string>{"a.txt", "b.txt"})) << "no temporaries left";
}

TEST_F(Output, NeverTheWorkingDirectoryOrAParent) {
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  std::ofstream("keep.txt") << "x";
  for (const char* target : {".", "./", "..", "/", ""}) {
    StagedDir s(target, true);
    EXPECT_NE(s.error().find("refusing to write results over the working directory"),
              std::string::npos)
        << "'" << target << "': " << s.error();
  }
  EXPECT_TRUE(fs::exists(dir_ / "keep.txt"));
  fs::current_path(cwd);
}

TEST_F(Output, AFileInTheWayIsAnError) {
  std::ofstream(dir_ / "file") << "x";
  StagedDir s((dir_ / "file").string(), true);
  EXPECT_NE(s.error().find("exists and is not a directory"), std::string::npos) << s.error();
}

// Issue 21 item 1: --force is checked again at commit. A result directory replaced while the run
// works by a foreign one (no marker) is left as it is, and the run fails; nothing is written.
TEST_F(Output, ADirectoryReplacedWhileWritingIsNotDeleted) {
  const fs::path out = dir_ / "res";
  {
    StagedDir first(out.string(), false);
    ASSERT_EQ(first.error(), "");
    std::ofstream(first.Path("a.txt")) << "old result";
    ASSERT_EQ(first.Commit(), "");
  }
  StagedDir again(out.string(), true);
  ASSERT_EQ(again.error(), "");
  std::ofstream(again.Path("a.txt")) << "new result";
  // Meanwhile somebody moves the result away and puts their own work in its place.
  fs::rename(out, dir_ / "moved");
  fs::create_directories(out);
  std::ofstream(out / "thesis.tex") << "precious";
  const std::string e = again.Commit();
  EXPECT_NE(e.find("is no longer an mvrp result"), std::string::npos) << e;
  EXPECT_EQ(Read(out / "thesis.tex"), "precious");
  EXPECT_EQ(Entries(out), std::vector<std::string>{"thesis.tex"});
  EXPECT_EQ(Read(dir_ / "moved" / "a.txt"), "old result");
}

// A marker that is a symbolic link (to a real marker elsewhere) does not make a directory an
// mvrp result.
TEST_F(Output, ASymlinkedMarkerIsNoMarker) {
  const fs::path real = dir_ / "real";
  {
    StagedDir r(real.string(), false);
    ASSERT_EQ(r.Commit(), "");
  }
  const fs::path foreign = dir_ / "foreign";
  fs::create_directories(foreign);
  std::ofstream(foreign / "data.bin") << "x";
  fs::create_symlink(real / kResultMarker, foreign / kResultMarker);
  StagedDir s(foreign.string(), true);
  EXPECT_NE(s.error().find("is not an mvrp result"), std::string::npos) << s.error();
  EXPECT_TRUE(fs::exists(foreign / "data.bin"));
}

}  // namespace
}  // namespace mvrp
