// Trajectory JSON (DESIGN §4) with a small reader for exactly what to_json() writes (any JSON
// value is accepted where the format allows it; unknown keys are ignored).
#include "riskplan/motion/trajectory.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace riskplan::motion {
namespace {

struct Json {
  enum Kind { Null, Bool, Number, String, Array, Object } kind = Null;
  double number = 0.0;
  bool boolean = false;
  std::string text;
  std::vector<Json> items;
  std::map<std::string, Json> fields;
};

class Reader {
 public:
  explicit Reader(const std::string& s) : s_(s) {}
  Json document() {
    Json v = value();
    ws();
    if (i_ != s_.size()) fail("trailing characters");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument("trajectory JSON: " + what + " at offset " + std::to_string(i_));
  }
  void ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
  }
  bool eat(char c) {
    ws();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!eat(c)) fail(std::string("expected '") + c + "'");
  }
  bool word(const char* w) {
    const std::size_t n = std::char_traits<char>::length(w);
    if (s_.compare(i_, n, w) == 0) {
      i_ += n;
      return true;
    }
    return false;
  }
  std::string str() {
    expect('"');
    std::string out;
    while (true) {
      if (i_ >= s_.size()) fail("unterminated string");
      const char c = s_[i_++];
      if (c == '"') break;
      if (c == '\\') {
        if (i_ >= s_.size()) fail("unterminated escape");
        const char e = s_[i_++];
        switch (e) {
          case 'n': out += '\n'; break;
          case 't': out += '\t'; break;
          case 'r': out += '\r'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'u': {
            if (i_ + 4 > s_.size()) fail("bad \\u escape");
            const unsigned cp = static_cast<unsigned>(std::stoul(s_.substr(i_, 4), nullptr, 16));
            i_ += 4;
            if (cp < 0x80) out += static_cast<char>(cp);
            else if (cp < 0x800) {
              out += static_cast<char>(0xC0 | (cp >> 6));
              out += static_cast<char>(0x80 | (cp & 0x3F));
            } else {
              out += static_cast<char>(0xE0 | (cp >> 12));
              out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
              out += static_cast<char>(0x80 | (cp & 0x3F));
            }
            break;
          }
          default: out += e;
        }
      } else {
        out += c;
      }
    }
    return out;
  }
  Json value() {
    ws();
    if (i_ >= s_.size()) fail("unexpected end");
    Json v;
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      v.kind = Json::Object;
      if (eat('}')) return v;
      do {
        ws();
        std::string k = str();
        expect(':');
        v.fields[k] = value();
      } while (eat(','));
      expect('}');
    } else if (c == '[') {
      ++i_;
      v.kind = Json::Array;
      if (eat(']')) return v;
      do v.items.push_back(value());
      while (eat(','));
      expect(']');
    } else if (c == '"') {
      v.kind = Json::String;
      v.text = str();
    } else if (word("true")) {
      v.kind = Json::Bool;
      v.boolean = true;
    } else if (word("false")) {
      v.kind = Json::Bool;
    } else if (word("null")) {
      v.kind = Json::Null;
    } else if (word("NaN")) {
      v.kind = Json::Number;
      v.number = std::nan("");
    } else {
      const char* start = s_.c_str() + i_;
      char* end = nullptr;
      v.number = std::strtod(start, &end);
      if (end == start) fail("expected a value");
      v.kind = Json::Number;
      i_ += static_cast<std::size_t>(end - start);
    }
    return v;
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

void num(std::ostringstream& os, double x) {
  if (std::isnan(x)) {
    os << "NaN";
    return;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  os << buf;
}

void str(std::ostringstream& os, const std::string& s) {
  os << '"';
  for (char c : s) {
    if (c == '"' || c == '\\') os << '\\' << c;
    else if (c == '\n') os << "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      os << buf;
    } else os << c;
  }
  os << '"';
}

const Json& field(const Json& o, const char* key) {
  auto it = o.fields.find(key);
  if (it == o.fields.end()) throw std::invalid_argument(std::string("trajectory JSON: missing key '") + key + "'");
  return it->second;
}

double number(const Json& v, const std::string& what) {
  if (v.kind == Json::Null) return std::nan("");
  if (v.kind != Json::Number) throw std::invalid_argument("trajectory JSON: " + what + ": expected a number");
  return v.number;
}

const Json& array(const Json& v, const std::string& what) {
  if (v.kind != Json::Array) throw std::invalid_argument("trajectory JSON: " + what + ": expected an array");
  return v;
}

}  // namespace

void Trajectory::validate() const {
  const std::size_t n = t.size();
  auto same = [&](std::size_t m, const char* name) {
    if (m != n)
      throw std::invalid_argument(std::string("Trajectory.") + name + ": expected " + std::to_string(n) + " samples (as t), got " +
                                  std::to_string(m));
  };
  same(static_cast<std::size_t>(position.rows()), "position");
  same(static_cast<std::size_t>(velocity.rows()), "velocity");
  same(heading.size(), "heading");
  same(action.size(), "action");
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t[i])) throw std::invalid_argument("Trajectory.t: sample " + std::to_string(i) + " is not finite");
    if (i > 0 && !(t[i] > t[i - 1])) throw std::invalid_argument("Trajectory.t: not strictly increasing at sample " + std::to_string(i));
    if (!position.row(i).allFinite() || !velocity.row(i).allFinite() || !std::isfinite(heading[i]))
      throw std::invalid_argument("Trajectory: sample " + std::to_string(i) + " has a non-finite position, velocity or heading");
    if (action[i] < 0 || (!action_names.empty() && static_cast<std::size_t>(action[i]) >= action_names.size()))
      throw std::invalid_argument("Trajectory.action: sample " + std::to_string(i) + " names action " + std::to_string(action[i]) +
                                  ", not one of the " + std::to_string(action_names.size()) + " actions");
  }
}

std::string Trajectory::to_json() const {
  validate();
  std::ostringstream os;
  os << "{\"format\": \"riskplan-trajectory\", \"version\": 1, \"plan_id\": ";
  str(os, plan_id);
  os << ", \"sample_rate_hz\": ";
  num(os, sample_rate_hz);
  os << ", \"length_m\": ";
  num(os, length_m);
  os << ", \"duration_s\": ";
  num(os, duration_s);
  os << ", \"min_clearance_m\": ";
  num(os, min_clearance_m);
  os << ",\n \"actions\": [";
  for (std::size_t i = 0; i < action_names.size(); ++i) {
    if (i) os << ", ";
    str(os, action_names[i]);
  }
  os << "],\n \"t\": [";
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (i) os << ", ";
    num(os, t[i]);
  }
  for (const auto& [key, m] : {std::pair<const char*, const Points*>{"position", &position}, {"velocity", &velocity}}) {
    os << "],\n \"" << key << "\": [";
    for (Eigen::Index i = 0; i < m->rows(); ++i) {
      if (i) os << ", ";
      os << '[';
      for (int k = 0; k < 3; ++k) {
        if (k) os << ", ";
        num(os, (*m)(i, k));
      }
      os << ']';
    }
  }
  os << "],\n \"heading\": [";
  for (std::size_t i = 0; i < heading.size(); ++i) {
    if (i) os << ", ";
    num(os, heading[i]);
  }
  os << "],\n \"action\": [";
  for (std::size_t i = 0; i < action.size(); ++i) {
    if (i) os << ", ";
    os << action[i];
  }
  os << "]}\n";
  return os.str();
}

Trajectory Trajectory::from_json(const std::string& text) {
  const Json root = Reader(text).document();
  if (root.kind != Json::Object) throw std::invalid_argument("trajectory JSON: expected an object");
  const Json& fmt = field(root, "format");
  if (fmt.kind != Json::String || fmt.text != "riskplan-trajectory")
    throw std::invalid_argument("trajectory JSON: format: expected \"riskplan-trajectory\"");
  if (number(field(root, "version"), "version") != 1.0) throw std::invalid_argument("trajectory JSON: version: expected 1");
  Trajectory tr;
  const Json& id = field(root, "plan_id");
  if (id.kind != Json::String) throw std::invalid_argument("trajectory JSON: plan_id: expected a string");
  tr.plan_id = id.text;
  auto opt = [&](const char* key, double& out) {
    auto it = root.fields.find(key);
    if (it != root.fields.end()) out = number(it->second, key);
  };
  opt("sample_rate_hz", tr.sample_rate_hz);
  opt("length_m", tr.length_m);
  opt("duration_s", tr.duration_s);
  opt("min_clearance_m", tr.min_clearance_m);
  if (auto it = root.fields.find("actions"); it != root.fields.end())
    for (const Json& a : array(it->second, "actions").items) {
      if (a.kind != Json::String) throw std::invalid_argument("trajectory JSON: actions: expected strings");
      tr.action_names.push_back(a.text);
    }
  for (const Json& v : array(field(root, "t"), "t").items) tr.t.push_back(number(v, "t"));
  for (const auto& [key, m] : {std::pair<const char*, Points*>{"position", &tr.position}, {"velocity", &tr.velocity}}) {
    const Json& a = array(field(root, key), key);
    m->resize(static_cast<Eigen::Index>(a.items.size()), 3);
    for (std::size_t i = 0; i < a.items.size(); ++i) {
      const Json& row = array(a.items[i], key);
      if (row.items.size() != 3)
        throw std::invalid_argument(std::string("trajectory JSON: ") + key + ": sample " + std::to_string(i) + " is not [x, y, z]");
      for (int k = 0; k < 3; ++k) (*m)(static_cast<Eigen::Index>(i), k) = number(row.items[k], key);
    }
  }
  for (const Json& v : array(field(root, "heading"), "heading").items) tr.heading.push_back(number(v, "heading"));
  for (const Json& v : array(field(root, "action"), "action").items) {
    const double a = number(v, "action");
    if (a != std::floor(a)) throw std::invalid_argument("trajectory JSON: action: expected integers");
    tr.action.push_back(static_cast<std::int32_t>(a));
  }
  tr.validate();
  return tr;
}

void Trajectory::save(const std::string& path) const {
  const std::string text = to_json();
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw std::runtime_error(path + ": cannot write the trajectory");
    f << text;
    if (!f.flush()) throw std::runtime_error(path + ": cannot write the trajectory");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot write the trajectory (rename failed)");
  }
}

Trajectory Trajectory::load(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open the trajectory");
  std::ostringstream ss;
  ss << f.rdbuf();
  try {
    return from_json(ss.str());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace riskplan::motion
