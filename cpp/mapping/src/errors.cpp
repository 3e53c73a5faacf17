#include "riskplan/mapping/errors.hpp"

#include <utility>

namespace riskplan::mapping {

namespace {
std::string located(const std::string& file, std::size_t line, const std::string& reason) {
  return line > 0 ? file + ":" + std::to_string(line) + ": " + reason : file + ": " + reason;
}
}  // namespace

MeshError::MeshError(std::string file, std::size_t line, const std::string& reason)
    : std::runtime_error(located(file, line, reason)), file_(std::move(file)), line_(line), reason_(reason) {}

MapFileError::MapFileError(std::string path, const std::string& reason)
    : std::runtime_error(path + ": " + reason), path_(std::move(path)) {}

}  // namespace riskplan::mapping
