#include "riskplan/mapping/errors.hpp"

#include <utility>

namespace riskplan::mapping {

namespace {
std::string located(const std::string& file, std::size_t line, const std::string& reason) {
  return line > 0 ? file + ":" + std::to_string(line) + ": " + reason : file + ": " + reason;
}
std::string keyed(const std::string& file, const std::string& key, const std::string& reason) {
  return key.empty() ? file + ": " + reason : file + ": " + key + ": " + reason;
}
}  // namespace

MeshError::MeshError(std::string file, std::size_t line, const std::string& reason)
    : std::runtime_error(located(file, line, reason)), file_(std::move(file)), line_(line), reason_(reason) {}

FileError::FileError(std::string path, std::string reason)
    : std::runtime_error(path + ": " + reason), path_(std::move(path)), reason_(std::move(reason)) {}

MapFileError::MapFileError(std::string path, const std::string& reason) : FileError(std::move(path), reason) {}

ArtifactError::ArtifactError(std::string file, std::string key, std::string reason)
    : std::invalid_argument(keyed(file, key, reason)), file_(std::move(file)), key_(std::move(key)), reason_(std::move(reason)) {}

ArtifactError::ArtifactError(std::string file, std::size_t line, std::size_t column, std::string reason)
    : std::invalid_argument(file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": invalid JSON: " + reason),
      file_(std::move(file)),
      line_(line),
      column_(column),
      reason_(std::move(reason)) {}

}  // namespace riskplan::mapping
