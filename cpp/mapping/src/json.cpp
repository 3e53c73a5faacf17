// riskplan's JSON artifacts on nlohmann-json: checked parsing, typed access with key paths, the
// format/version header and strict output (see json.hpp).
#include "riskplan/mapping/json.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_set>
#include <utility>

#include "riskplan/mapping/errors.hpp"

namespace riskplan::mapping::json {
namespace {

/// One open container while parsing: a list counts its elements, an object remembers its keys
/// (hashed) and the last one.
struct Frame {
  bool list = false;
  std::size_t index = 0;
  std::unordered_set<std::string> keys;
  std::string last;
};

/// A key as messages show it: at most 60 bytes, cut at a UTF-8 character boundary.
std::string shown_key(const std::string& k) {
  if (k.size() <= 60) return k;
  std::size_t n = 57;
  while (n > 0 && (static_cast<unsigned char>(k[n]) & 0xC0) == 0x80) --n;
  return k.substr(0, n) + "...";
}

/// The key path of the value being read inside the first `n` open containers.
std::string path_of(const std::vector<Frame>& frames, std::size_t n) {
  std::string p;
  for (std::size_t i = 0; i < n; ++i) {
    const Frame& f = frames[i];
    if (f.list) {
      p += "[" + std::to_string(f.index) + "]";
    } else if (!f.keys.empty()) {
      if (!p.empty()) p += '.';
      p += shown_key(f.last);
    }
  }
  return p;
}

/// nlohmann's message without its "[json.exception.parse_error.101] parse error at line 1,
/// column 2: " prefix.
std::string bare_message(const char* what) {
  std::string m(what);
  if (m.rfind("[json.exception.", 0) == 0) {
    const std::size_t close = m.find("] ");
    if (close != std::string::npos) m = m.substr(close + 2);
  }
  if (m.rfind("parse error", 0) == 0) {
    const std::size_t colon = m.find(": ");
    if (colon != std::string::npos) m = m.substr(colon + 2);
  }
  return m;
}

/// Line and column (from 1) of the byte that nlohmann's parse_error::byte names (1-based, the last
/// byte read; one past the end at the end of the text).
std::pair<std::size_t, std::size_t> line_column(const std::string& text, std::size_t byte) {
  const std::size_t at = std::min(byte > 0 ? byte - 1 : 0, text.size());
  const std::size_t line = 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  const std::size_t newline = at == 0 ? std::string::npos : text.rfind('\n', at - 1);
  const std::size_t column = newline == std::string::npos ? at + 1 : at - newline;
  return {line, column};
}

/// Thrown by parse()'s fast pass at nesting too deep or a key twice; the tracking pass then reads
/// the text again to say where.
struct Retrace {};

/// Parses `text` keeping the key path of every value (which costs a string per key), to name the
/// place of a document parse() refused.
Json parse_tracked(const std::string& text, const std::string& file, int max_depth) {
  using Event = Json::parse_event_t;
  std::vector<Frame> frames;
  const Json::parser_callback_t track = [&](int /*depth*/, Event event, Json& parsed) {
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        if (frames.size() >= static_cast<std::size_t>(max_depth))
          throw ArtifactError(file, path_of(frames, frames.size()),
                              "nested deeper than " + std::to_string(max_depth) + " levels (riskplan artifacts nest a few levels)");
        frames.push_back(Frame{event == Event::array_start, 0, {}, {}});
        break;
      case Event::key: {
        Frame& f = frames.back();
        const std::string& k = parsed.get_ref<const std::string&>();
        if (f.keys.size() >= kMaxKeys)
          throw ArtifactError(file, path_of(frames, frames.size() - 1),
                              "an object with more than " + std::to_string(kMaxKeys) + " keys (riskplan artifacts have a few dozen)");
        if (!f.keys.insert(k).second)
          throw ArtifactError(file, path_of(frames, frames.size() - 1), "the key '" + shown_key(k) + "' appears twice");
        f.last = k;
        break;
      }
      case Event::object_end:
      case Event::array_end:
        frames.pop_back();
        if (!frames.empty() && frames.back().list) ++frames.back().index;
        break;
      case Event::value:
        if (!frames.empty() && frames.back().list) ++frames.back().index;
        break;
    }
    return true;
  };
  try {
    return Json::parse(text, track);
  } catch (const Json::parse_error& e) {
    const auto [line, column] = line_column(text, e.byte);
    throw ArtifactError(file, line, column, bare_message(e.what()));
  } catch (const Json::exception& e) {  // a number too large for a double
    throw ArtifactError(file, path_of(frames, frames.size()), "invalid JSON: " + bare_message(e.what()));
  }
}

}  // namespace

Json parse(const std::string& text, const std::string& file, int max_depth) {
  using Event = Json::parse_event_t;
  // The fast pass limits the depth and the keys of each object, and counts them: fewer members
  // than keys means a key came twice. nlohmann's parser is iterative, so a deep document cannot overflow the stack
  // before the limit is reached.
  std::vector<std::size_t> keys;
  const Json::parser_callback_t check = [&](int depth, Event event, Json& parsed) {
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        if (depth >= max_depth) throw Retrace{};
        keys.push_back(0);
        break;
      case Event::key:
        // Before nlohmann inserts the key: its ordered objects insert in linear time.
        if (++keys.back() > kMaxKeys) throw Retrace{};
        break;
      case Event::object_end:
        if (parsed.size() != keys.back()) throw Retrace{};
        keys.pop_back();
        break;
      case Event::array_end: keys.pop_back(); break;
      case Event::value: break;
    }
    return true;
  };
  try {
    return Json::parse(text, check);
  } catch (const Retrace&) {
    return parse_tracked(text, file, max_depth);
  } catch (const Json::parse_error& e) {
    const auto [line, column] = line_column(text, e.byte);
    throw ArtifactError(file, line, column, bare_message(e.what()));
  } catch (const Json::exception&) {
    return parse_tracked(text, file, max_depth);
  }
}

std::string describe(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return v.get<bool>() ? "true" : "false";
    case Json::value_t::array: return v.empty() ? "an empty list" : "a list";
    case Json::value_t::object: return v.empty() ? "an empty object" : "an object";
    case Json::value_t::string: {
      const std::string& s = v.get_ref<const std::string&>();
      if (s.size() <= 40) return Json(s).dump(-1, ' ', false, Json::error_handler_t::replace);
      return Json(s.substr(0, 37) + "...").dump(-1, ' ', false, Json::error_handler_t::replace);
    }
    default: return v.dump();
  }
}

// ----------------------------------------------------------------------------------------------
// Node
// ----------------------------------------------------------------------------------------------

void Node::fail(const std::string& reason) const { throw ArtifactError(*file_, key_, reason); }

void Node::expected(const char* what) const { fail(std::string("expected ") + what + ", got " + describe(*value_)); }

Node Node::operator[](const char* key) const {
  if (!value_->is_object()) expected("an object");
  const auto it = value_->find(key);
  if (it == value_->end()) fail(std::string("missing key '") + key + "'");
  return Node(&*it, key_.empty() ? std::string(key) : key_ + "." + key, file_);
}

void Node::only_keys(std::initializer_list<const char*> keys) const {
  if (!value_->is_object()) expected("an object");
  for (const auto& item : value_->items()) {
    const bool known = std::any_of(keys.begin(), keys.end(), [&](const char* k) { return item.key() == k; });
    if (!known) fail("unknown key '" + shown_key(item.key()) + "'");
  }
}

std::string Node::child_key(std::size_t i) const { return key_ + "[" + std::to_string(i) + "]"; }

Node Node::at(std::size_t i) const {
  if (!value_->is_array()) expected("a list");
  if (i >= value_->size()) fail("expected at least " + std::to_string(i + 1) + " entries, got " + std::to_string(value_->size()));
  return Node(&(*value_)[i], child_key(i), file_);
}

std::size_t Node::size() const {
  if (!value_->is_array()) expected("a list");
  return value_->size();
}

double Node::number() const {
  if (!value_->is_number()) expected("a number");
  return value_->get<double>();
}

double Node::number_or_null() const {
  if (value_->is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!value_->is_number()) expected("a number or null");
  return value_->get<double>();
}

double Node::number_in(double lo, double hi) const {
  const double x = number();
  if (x >= lo && x <= hi) return x;
  Json a(lo), b(hi);
  if (std::isinf(hi)) fail("expected a number >= " + a.dump() + ", got " + describe(*value_));
  fail("expected a number in [" + a.dump() + ", " + b.dump() + "], got " + describe(*value_));
}

std::int64_t Node::integer() const {
  if (value_->is_number_unsigned()) {
    if (value_->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) expected("an integer");
    return value_->get<std::int64_t>();
  }
  if (value_->is_number_integer()) return value_->get<std::int64_t>();
  if (value_->is_number_float()) {
    // 3.0 is 3; the range is that of the integers a double represents exactly.
    const double x = value_->get<double>();
    if (x == std::floor(x) && std::abs(x) <= 9007199254740992.0) return static_cast<std::int64_t>(x);
  }
  expected("an integer");
}

std::uint64_t Node::count() const {
  const std::int64_t k = integer();
  if (k < 0) expected("an integer >= 0");
  return static_cast<std::uint64_t>(k);
}

std::size_t Node::index(std::size_t n, const char* what) const {
  const std::int64_t k = integer();
  if (k < 0 || static_cast<std::uint64_t>(k) >= n) {
    if (n == 0) fail(std::string("expected an index into the ") + what + ", which are none, got " + describe(*value_));
    fail("expected an index into the " + std::to_string(n) + " " + what + " (0 to " + std::to_string(n - 1) + "), got " +
         describe(*value_));
  }
  return static_cast<std::size_t>(k);
}

bool Node::boolean() const {
  if (!value_->is_boolean()) expected("true or false");
  return value_->get<bool>();
}

const std::string& Node::string() const {
  if (!value_->is_string()) expected("a string");
  return value_->get_ref<const std::string&>();
}

Eigen::Vector3d Node::vector3() const {
  if (!value_->is_array() || value_->size() != 3) expected("[x, y, z]");
  return {at(0).number(), at(1).number(), at(2).number()};
}

std::vector<double> Node::numbers() const {
  const std::size_t n = size();
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Json& v = (*value_)[i];
    if (!v.is_number()) at(i).expected("a number");
    out[i] = v.get<double>();
  }
  return out;
}

std::vector<std::int64_t> Node::integers() const {
  const std::size_t n = size();
  std::vector<std::int64_t> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Json& v = (*value_)[i];
    // JSON reads a non-negative integer as unsigned: take both without the checked path.
    if (v.is_number_unsigned() && v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      out[i] = static_cast<std::int64_t>(v.get<std::uint64_t>());
    else if (v.is_number_integer() && !v.is_number_unsigned())
      out[i] = v.get<std::int64_t>();
    else
      out[i] = at(i).integer();
  }
  return out;
}

Points Node::points() const {
  const std::size_t n = size();
  Points out(static_cast<Eigen::Index>(n), 3);
  for (std::size_t i = 0; i < n; ++i) {
    const Json& row = (*value_)[i];
    const bool fast = row.is_array() && row.size() == 3 && row[0].is_number() && row[1].is_number() && row[2].is_number();
    const Eigen::Vector3d p = fast ? Eigen::Vector3d(row[0].get<double>(), row[1].get<double>(), row[2].get<double>())
                                   : at(i).vector3();
    out.row(static_cast<Eigen::Index>(i)) = p.transpose();
  }
  return out;
}

std::vector<std::string> Node::strings() const {
  const std::size_t n = size();
  std::vector<std::string> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(at(i).string());
  return out;
}

int check_header(const Node& root, const std::string& format, int newest) {
  if (!root.value().is_object())
    root.fail("expected an object (a " + format + " document), got " + describe(root.value()));
  if (!root.value().contains("format")) root.fail("no 'format' key: not a " + format + " document");
  const Node f = root["format"];
  const std::string& name = f.string();
  if (name != format) root.fail("format '" + shown_key(name) + "' is not '" + format + "'");
  const Node v = root["version"];
  const std::int64_t version = v.integer();
  if (version < 1) v.fail("expected an integer >= 1, got " + describe(v.value()));
  if (version > newest)
    root.fail("version " + std::to_string(version) + " is newer than the " + std::to_string(newest) + " this riskplan reads");
  return static_cast<int>(version);
}

// ----------------------------------------------------------------------------------------------
// Writing
// ----------------------------------------------------------------------------------------------

namespace {

/// The recursive writer; it keeps the key path as a stack (built into a string only for an error).
class Writer {
 public:
  explicit Writer(int expand) : expand_(expand) {}

  void value(const Json& v, int depth) {
    switch (v.type()) {
      case Json::value_t::object: {
        if (v.empty()) {
          out_ += "{}";
          return;
        }
        const bool lines = depth < expand_;
        out_ += '{';
        bool first = true;
        for (const auto& item : v.items()) {
          separator(first, lines, depth);
          out_ += Json(item.key()).dump(-1, ' ', false, Json::error_handler_t::replace);
          out_ += ": ";
          path_.push_back({&item.key(), 0});
          value(item.value(), depth + 1);
          path_.pop_back();
        }
        close(lines, depth, '}');
        return;
      }
      case Json::value_t::array: {
        if (v.empty()) {
          out_ += "[]";
          return;
        }
        const bool lines = depth < expand_;
        out_ += '[';
        bool first = true;
        for (std::size_t i = 0; i < v.size(); ++i) {
          separator(first, lines, depth);
          path_.push_back({nullptr, i});
          value(v[i], depth + 1);
          path_.pop_back();
        }
        close(lines, depth, ']');
        return;
      }
      case Json::value_t::number_float:
        if (!std::isfinite(v.get<double>())) fail("not a finite number (JSON has no NaN or Infinity)");
        out_ += v.dump();
        return;
      case Json::value_t::string:
        try {
          out_ += v.dump();
        } catch (const Json::type_error&) {
          fail("not valid UTF-8");
        }
        return;
      default: out_ += v.dump(); return;
    }
  }

  std::string take() { return std::move(out_); }

 private:
  struct Step {
    const std::string* key;  ///< an object's key, or null for a list's element
    std::size_t index;
  };

  void separator(bool& first, bool lines, int depth) {
    if (!first) out_ += ',';
    if (lines) {
      out_ += '\n';
      out_.append(static_cast<std::size_t>(2 * (depth + 1)), ' ');
    } else if (!first) {
      out_ += ' ';
    }
    first = false;
  }
  void close(bool lines, int depth, char bracket) {
    if (lines) {
      out_ += '\n';
      out_.append(static_cast<std::size_t>(2 * depth), ' ');
    }
    out_ += bracket;
  }
  [[noreturn]] void fail(const std::string& reason) const {
    std::string p;
    for (const Step& s : path_) {
      if (s.key) p += (p.empty() ? "" : ".") + *s.key;
      else p += "[" + std::to_string(s.index) + "]";
    }
    throw std::invalid_argument((p.empty() ? std::string("JSON document") : p) + ": " + reason);
  }

  int expand_;
  std::string out_;
  std::vector<Step> path_;
};

}  // namespace

std::string dump(const Json& doc, int expand) {
  Writer w(expand);
  w.value(doc, 0);
  std::string out = w.take();
  out += '\n';
  return out;
}

}  // namespace riskplan::mapping::json
