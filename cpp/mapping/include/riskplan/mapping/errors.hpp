#pragma once
/// @file
/// Errors of riskplan::mapping that carry more than a message.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace riskplan::mapping {

/// A mesh file (OBJ, STL) that cannot be read. what() is "file:line: reason" (line 0 when the
/// problem is not tied to a line: a missing file, a truncated binary STL).
class MeshError : public std::runtime_error {
 public:
  MeshError(std::string file, std::size_t line, const std::string& reason);
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  /// The message without the location prefix.
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string reason_;
};

/// An occupancy map file that cannot be written or read (bad path, not an octree, truncated).
/// what() starts with the path.
class MapFileError : public std::runtime_error {
 public:
  MapFileError(std::string path, const std::string& reason);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace riskplan::mapping
