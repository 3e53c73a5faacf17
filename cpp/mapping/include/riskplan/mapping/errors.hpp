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

/// A file that cannot be read or written (no such file or folder, no permission, a full disk).
/// what() is "path: reason".
class FileError : public std::runtime_error {
 public:
  FileError(std::string path, std::string reason);
  const std::string& path() const { return path_; }
  /// The message without the path.
  const std::string& reason() const { return reason_; }

 private:
  std::string path_;
  std::string reason_;
};

/// An occupancy map file that cannot be written or read (bad path, not an octree, truncated).
/// what() starts with the path.
class MapFileError : public FileError {
 public:
  MapFileError(std::string path, const std::string& reason);
};

/// A JSON artifact of riskplan (roadmap.json, a trajectory; docs/formats.md) that is not what its
/// format says: what() is "file: key: reason" with the key path of the offending value
/// (`edges[3].collision_probability`; "file: reason" for the document itself), or
/// "file:line:column: invalid JSON: reason" for a syntax error.
class ArtifactError : public std::invalid_argument {
 public:
  ArtifactError(std::string file, std::string key, std::string reason);
  /// A syntax error at a line and column (both from 1).
  ArtifactError(std::string file, std::size_t line, std::size_t column, std::string reason);
  const std::string& file() const { return file_; }
  /// The key path ("" for the document itself or a syntax error).
  const std::string& key() const { return key_; }
  /// Line and column of a syntax error, else 0.
  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, key_;
  std::size_t line_ = 0, column_ = 0;
  std::string reason_;
};

}  // namespace riskplan::mapping
