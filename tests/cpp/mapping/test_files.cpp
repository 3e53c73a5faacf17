// write_file_atomically and read_file: the new contents replace the old in one step, and a write
// that fails part-way or cannot replace the file leaves the old file intact and no temporary file.

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/stat.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <string>
#include <vector>

#include "helpers.hpp"
#include "riskplan/mapping/errors.hpp"
#include "riskplan/mapping/files.hpp"

using namespace riskplan::mapping;
using riskplan::mapping::testing::read_bytes;
using riskplan::mapping::testing::TempDir;

namespace {

std::vector<std::string> names_in(const TempDir& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Files, WriteReplacesTheContentsAndReadGivesThemBack) {
  TempDir dir;
  const std::string path = dir.file("a.txt");
  write_file_atomically(path, "first\n");
  EXPECT_EQ(read_file(path), "first\n");
  std::string big(3'000'000, 'x');
  big[12345] = '\0';  // binary contents survive
  write_file_atomically(path, big);
  EXPECT_EQ(read_file(path), big);
  write_file_atomically(path, "");
  EXPECT_EQ(read_file(path), "");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"a.txt"});
  // The usual permissions, not a temporary file's 0600: 0666 less the umask.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask);
}

TEST(Files, FailedWriteLeavesTheOldFileAndNoTemporaryFile) {
  TempDir dir;
  const std::string path = dir.file("model.json");
  write_file_atomically(path, "old contents\n");
  // A file size limit below the new contents' size: the write fails part-way (EFBIG).
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  auto* previous = std::signal(SIGXFSZ, SIG_IGN);
  rlimit low = old;
  low.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &low), 0);
  std::string what;
  try {
    write_file_atomically(path, std::string(100'000, 'n'));
  } catch (const FileError& e) {
    what = e.what();
    EXPECT_EQ(e.path(), path);
  }
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);
  EXPECT_EQ(what.rfind(path + ": write failed: ", 0), 0u) << what;
  EXPECT_EQ(read_bytes(path), "old contents\n");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"model.json"});
}

TEST(Files, RefusedTargetsLeaveNoTemporaryFile) {
  TempDir dir;
  // A non-empty directory in the file's place: checked first, so nothing is created.
  std::filesystem::create_directories(dir.file("taken/inside"));
  try {
    write_file_atomically(dir.file("taken"), "x");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("taken") + ": cannot write: is a directory");
  }
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"taken"});
  try {
    write_file_atomically(dir.file("no/such/dir/f.txt"), "x");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_EQ(e.reason(), "cannot write: the directory " + dir.file("no/such/dir") + " does not exist");
  }
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"taken"});
}

TEST(Files, ReadErrorsNameTheFile) {
  TempDir dir;
  try {
    read_file(dir.file("missing.json"));
    FAIL();
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("missing.json") + ": cannot open: No such file or directory");
  }
  EXPECT_THROW(read_file(dir.path().string()), FileError);
}

}  // namespace
