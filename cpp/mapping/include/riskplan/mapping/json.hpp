#pragma once
/// @file
/// riskplan's JSON artifacts (roadmap.json, trajectories; docs/formats.md) on nlohmann-json:
/// strict parsing (syntax errors with line and column, nesting limited to a small depth, no key
/// twice in an object), typed access that names the file and the key path of a bad value, the
/// format/version header every artifact starts with, and strict RFC 8259 output (no NaN or
/// Infinity). No other riskplan header includes this one; including it needs nlohmann_json
/// (riskplan's package config finds it).

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "riskplan/mapping/types.hpp"

namespace riskplan::mapping::json {

/// Objects keep their keys in the order they were written (format and version first).
using Json = nlohmann::ordered_json;

/// The deepest nesting a riskplan artifact may have (the formats nest at most four levels).
constexpr int kMaxDepth = 16;
/// The most keys one object of an artifact may have (the formats' objects have a few dozen):
/// nlohmann's ordered objects insert in linear time, so an object of a million keys would take
/// hours to read.
constexpr std::size_t kMaxKeys = 256;

/// The document in `text`, which was read from `file` (named in messages). Throws ArtifactError
/// (errors.hpp): "file:line:column: invalid JSON: ..." for a syntax error (NaN and Infinity are
/// not JSON), "file: key: ..." for a container nested deeper than `max_depth` levels, an object
/// with a key twice or with more than kMaxKeys keys.
Json parse(const std::string& text, const std::string& file, int max_depth = kMaxDepth);

/// "null", "true", "3.5", "\"text\"" (long strings cut), "a list", "an object": a value in a message.
std::string describe(const Json& value);

/// A value of a parsed document and its key path (`edges[3].collision_probability`). The typed
/// accessors return the value or throw ArtifactError naming the file, the key path, what was
/// expected and what is there. A Node refers to the document and the file name it was made
/// from, which must outlive it.
class Node {
 public:
  /// The document's root (key path "").
  Node(const Json& root, const std::string& file) : value_(&root), file_(&file) {}

  const Json& value() const { return *value_; }
  const std::string& key() const { return key_; }
  const std::string& file() const { return *file_; }
  [[noreturn]] void fail(const std::string& reason) const;

  bool is_null() const { return value_->is_null(); }
  /// Member `key` of this object (fails when this is not an object or has no such key).
  Node operator[](const char* key) const;
  /// Fails unless this is an object whose keys are all among `keys`.
  void only_keys(std::initializer_list<const char*> keys) const;
  /// Element `i` of this list (fails when this is not a list or is shorter).
  Node at(std::size_t i) const;
  /// The length of this list (fails when this is not a list).
  std::size_t size() const;

  /// A finite number.
  double number() const;
  /// A finite number, or NaN for null (for values the format documents as nullable).
  double number_or_null() const;
  /// A finite number >= lo (and <= hi).
  double number_in(double lo, double hi = std::numeric_limits<double>::infinity()) const;
  /// An integer (a JSON number with no fractional part).
  std::int64_t integer() const;
  /// An integer >= 0.
  std::uint64_t count() const;
  /// An integer in [0, n): an index into the `n` entries that `what` names ("waypoints").
  std::size_t index(std::size_t n, const char* what) const;
  bool boolean() const;
  const std::string& string() const;
  /// [x, y, z] of finite numbers.
  Eigen::Vector3d vector3() const;
  /// A list of finite numbers.
  std::vector<double> numbers() const;
  /// A list of integers.
  std::vector<std::int64_t> integers() const;
  /// A list of [x, y, z], as (N, 3) rows.
  Points points() const;
  /// A list of strings.
  std::vector<std::string> strings() const;

 private:
  Node(const Json* value, std::string key, const std::string* file) : value_(value), key_(std::move(key)), file_(file) {}
  std::string child_key(std::size_t i) const;
  [[noreturn]] void expected(const char* what) const;

  const Json* value_;
  std::string key_;
  const std::string* file_;
};

/// Checks an artifact's header: `root` is an object whose "format" is `format` and whose
/// "version" is an integer from 1 to `newest` (the newest this build reads); returns the version.
/// Fails with "file: format 'x' is not 'riskplan.roadmap'" or "file: version 3 is newer than the 1
/// this riskplan reads".
int check_header(const Node& root, const std::string& format, int newest);

/// `x`, or null when it is NaN: for values the format documents as nullable.
inline Json number_or_null(double x) { return x == x ? Json(x) : Json(nullptr); }
/// [x, y, z].
inline Json vector3(const Eigen::Vector3d& p) { return Json::array({p.x(), p.y(), p.z()}); }

/// `doc` as JSON text ending in a newline: containers less than `expand` levels deep with one
/// element per line (indented two spaces per level), deeper ones on one line. Throws
/// std::invalid_argument naming the key path of a NaN or infinite number (JSON has none: a
/// nullable value must be null) or of a string that is not UTF-8.
std::string dump(const Json& doc, int expand);

}  // namespace riskplan::mapping::json
