// Atomic file writes (temporary file + rename) and whole-file reads.
#include "riskplan/mapping/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "riskplan/mapping/errors.hpp"

namespace riskplan::mapping {
namespace {

std::atomic<unsigned> temp_counter{0};

std::string error_text(int err) { return std::strerror(err); }

/// Writes all of `data` to `fd`, retrying short writes and interruptions; false with errno set.
bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& contents) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (fs::is_directory(target, ec)) throw FileError(path, "cannot write: is a directory");
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) throw FileError(path, "cannot write: the directory " + dir.string() + " does not exist");
  // A name no other writer uses: the process id, a per-process counter, retried while it exists.
  fs::path tmp;
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    tmp = dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                 std::to_string(temp_counter.fetch_add(1)));
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && (errno != EEXIST || attempt > 100)) throw FileError(path, "cannot write in " + dir.string() + ": " + error_text(errno));
  }
  const bool written = write_all(fd, contents.data(), contents.size());
  const int write_errno = errno;
  const bool closed = ::close(fd) == 0;
  const int close_errno = errno;
  if (!written || !closed) {
    fs::remove(tmp, ec);
    throw FileError(path, "write failed: " + error_text(written ? close_errno : write_errno));
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    fs::remove(tmp, ec);
    throw FileError(path, "cannot replace the file: " + error_text(err));
  }
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw FileError(path, "cannot open: is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open: " + error_text(errno));
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw FileError(path, "cannot read: " + error_text(errno));
  return data;
}

}  // namespace riskplan::mapping
