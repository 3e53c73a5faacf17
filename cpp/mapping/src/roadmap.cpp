// Roadmap construction on the occupancy map (waypoints, critical passages, edges with clearance,
// travel time and collision probability) and its JSON form. The model is documented in roadmap.hpp.
#include "riskplan/mapping/roadmap.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <queue>
#include <set>
#include <sstream>
#include <utility>

#include <Eigen/Geometry>
#include <octomap/OcTree.h>

#include "parallel.hpp"
#include "riskplan/mapping/occupancy_map.hpp"

namespace riskplan::mapping {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSqrt3 = 1.7320508075688772;
/// Probes stop at this many standard deviations: Phi(-6) ~ 1e-9.
constexpr double kProbeSigmas = 6.0;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool ppddl_name(const std::string& s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isalnum(c) || c == '_' || c == '-'; });
}

std::string fmt_point(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.3g, %.3g, %.3g)", p.x(), p.y(), p.z());
  return buf;
}

std::string fmt(double x, int digits = 3) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

// ----------------------------------------------------------------------------------------------
// A small JSON value with a writer and a strict reader (the roadmap file format needs no more).
// ----------------------------------------------------------------------------------------------
namespace json {

class Value {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };
  Value() = default;
  explicit Value(double x) : type_(Type::Number), num_(x) {}
  explicit Value(bool b) : type_(Type::Bool), bool_(b) {}
  explicit Value(std::string s) : type_(Type::String), str_(std::move(s)) {}
  explicit Value(const char* s) : type_(Type::String), str_(s) {}
  static Value array() {
    Value v;
    v.type_ = Type::Array;
    return v;
  }
  static Value object() {
    Value v;
    v.type_ = Type::Object;
    return v;
  }
  bool is_array() const { return type_ == Type::Array; }
  bool is_object() const { return type_ == Type::Object; }
  std::size_t size() const { return type_ == Type::Array ? items_.size() : members_.size(); }
  void push(Value v) { items_.push_back(std::move(v)); }
  void set(const std::string& key, Value v) { members_.emplace_back(key, std::move(v)); }
  bool has(const std::string& key) const {
    return std::any_of(members_.begin(), members_.end(), [&](const auto& m) { return m.first == key; });
  }
  const Value& at(std::size_t i) const {
    if (type_ != Type::Array || i >= items_.size()) throw std::invalid_argument("roadmap JSON: index out of range");
    return items_[i];
  }
  const Value& at(const std::string& key) const {
    for (const auto& m : members_)
      if (m.first == key) return m.second;
    throw std::invalid_argument("roadmap JSON: missing key '" + key + "'");
  }
  double number(const std::string& what) const {
    if (type_ != Type::Number) throw std::invalid_argument("roadmap JSON: " + what + ": expected a number");
    return num_;
  }
  bool boolean(const std::string& what) const {
    if (type_ != Type::Bool) throw std::invalid_argument("roadmap JSON: " + what + ": expected true or false");
    return bool_;
  }
  const std::string& string(const std::string& what) const {
    if (type_ != Type::String) throw std::invalid_argument("roadmap JSON: " + what + ": expected a string");
    return str_;
  }

  std::string dump(int indent) const {
    std::string out;
    write(out, indent, 0);
    return out;
  }

  Type type_ = Type::Null;
  double num_ = 0.0;
  bool bool_ = false;
  std::string str_;
  std::vector<Value> items_;
  std::vector<std::pair<std::string, Value>> members_;

 private:
  static void quote(std::string& out, const std::string& s) {
    out += '"';
    for (unsigned char c : s) {
      switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\t': out += "\\t"; break;
        case '\r': out += "\\r"; break;
        default:
          if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
          } else {
            out += static_cast<char>(c);
          }
      }
    }
    out += '"';
  }
  /// Short arrays of numbers (points) stay on one line.
  bool flat() const {
    return type_ == Type::Array && items_.size() <= 4 &&
           std::all_of(items_.begin(), items_.end(), [](const Value& v) { return v.type_ == Type::Number; });
  }
  void write(std::string& out, int indent, int depth) const {
    const std::string pad(static_cast<std::size_t>(indent * (depth + 1)), ' ');
    const std::string end_pad(static_cast<std::size_t>(indent * depth), ' ');
    switch (type_) {
      case Type::Null: out += "null"; break;
      case Type::Bool: out += bool_ ? "true" : "false"; break;
      case Type::Number: {
        if (!std::isfinite(num_)) {
          out += "null";
          break;
        }
        char buf[32];
        if (num_ == std::floor(num_) && std::abs(num_) < 1e15) std::snprintf(buf, sizeof buf, "%.0f", num_);
        else std::snprintf(buf, sizeof buf, "%.17g", num_);
        out += buf;
        break;
      }
      case Type::String: quote(out, str_); break;
      case Type::Array:
        if (items_.empty()) {
          out += "[]";
        } else if (flat()) {
          out += '[';
          for (std::size_t i = 0; i < items_.size(); ++i) {
            if (i) out += ", ";
            items_[i].write(out, indent, depth + 1);
          }
          out += ']';
        } else {
          out += "[\n";
          for (std::size_t i = 0; i < items_.size(); ++i) {
            out += pad;
            items_[i].write(out, indent, depth + 1);
            out += i + 1 < items_.size() ? ",\n" : "\n";
          }
          out += end_pad + "]";
        }
        break;
      case Type::Object:
        if (members_.empty()) {
          out += "{}";
          break;
        }
        out += "{\n";
        for (std::size_t i = 0; i < members_.size(); ++i) {
          out += pad;
          quote(out, members_[i].first);
          out += ": ";
          members_[i].second.write(out, indent, depth + 1);
          out += i + 1 < members_.size() ? ",\n" : "\n";
        }
        out += end_pad + "}";
        break;
    }
  }
};

class Reader {
 public:
  explicit Reader(const std::string& text) : s_(text) {}
  Value document() {
    Value v = value(0);
    skip();
    if (i_ != s_.size()) fail("unexpected text after the document");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    std::size_t line = 1, col = 1;
    for (std::size_t k = 0; k < i_ && k < s_.size(); ++k) {
      if (s_[k] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    throw std::invalid_argument("roadmap JSON: line " + std::to_string(line) + ", column " + std::to_string(col) + ": " + what);
  }
  void skip() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
  }
  bool literal(const char* word) {
    const std::size_t n = std::strlen(word);
    if (s_.compare(i_, n, word) == 0) {
      i_ += n;
      return true;
    }
    return false;
  }
  Value value(int depth) {
    if (depth > 64) fail("nesting too deep");
    skip();
    if (i_ >= s_.size()) fail("unexpected end of text");
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      Value v = Value::object();
      skip();
      if (i_ < s_.size() && s_[i_] == '}') {
        ++i_;
        return v;
      }
      for (;;) {
        skip();
        if (i_ >= s_.size() || s_[i_] != '"') fail("expected a key string");
        std::string key = string();
        skip();
        if (i_ >= s_.size() || s_[i_] != ':') fail("expected ':'");
        ++i_;
        if (v.has(key)) fail("duplicate key '" + key + "'");
        v.set(key, value(depth + 1));
        skip();
        if (i_ < s_.size() && s_[i_] == ',') {
          ++i_;
          continue;
        }
        if (i_ < s_.size() && s_[i_] == '}') {
          ++i_;
          return v;
        }
        fail("expected ',' or '}'");
      }
    }
    if (c == '[') {
      ++i_;
      Value v = Value::array();
      skip();
      if (i_ < s_.size() && s_[i_] == ']') {
        ++i_;
        return v;
      }
      for (;;) {
        v.push(value(depth + 1));
        skip();
        if (i_ < s_.size() && s_[i_] == ',') {
          ++i_;
          continue;
        }
        if (i_ < s_.size() && s_[i_] == ']') {
          ++i_;
          return v;
        }
        fail("expected ',' or ']'");
      }
    }
    if (c == '"') return Value(string());
    if (literal("true")) return Value(true);
    if (literal("false")) return Value(false);
    if (literal("null")) return Value();
    if (c == '-' || (c >= '0' && c <= '9')) {
      const char* begin = s_.c_str() + i_;
      char* end = nullptr;
      const double x = std::strtod(begin, &end);
      if (end == begin) fail("bad number");
      i_ += static_cast<std::size_t>(end - begin);
      return Value(x);
    }
    fail(std::string("unexpected character '") + c + "'");
  }
  std::string string() {
    ++i_;  // opening quote
    std::string out;
    while (i_ < s_.size()) {
      const char c = s_[i_++];
      if (c == '"') return out;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= s_.size()) break;
      const char e = s_[i_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          if (i_ + 4 > s_.size()) fail("bad \\u escape");
          const unsigned long code = std::strtoul(s_.substr(i_, 4).c_str(), nullptr, 16);
          i_ += 4;
          if (code < 0x80) {
            out += static_cast<char>(code);
          } else if (code < 0x800) {
            out += static_cast<char>(0xC0 | (code >> 6));
            out += static_cast<char>(0x80 | (code & 0x3F));
          } else {
            out += static_cast<char>(0xE0 | (code >> 12));
            out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (code & 0x3F));
          }
          break;
        }
        default: fail("bad escape");
      }
    }
    fail("unterminated string");
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

Value parse(const std::string& text) { return Reader(text).document(); }

}  // namespace json

// ----------------------------------------------------------------------------------------------
// The clearance and occupancy grid: dense copies of the map's distance transform and occupancy
// over the region the roadmap needs, aligned with the octree's voxel centres ((i + 1/2) res).
// ----------------------------------------------------------------------------------------------
class Field {
 public:
  /// `unknown_as_occupied`: the distance transform counts unknown voxels as obstacles.
  /// `cautious`: also keep a second transform that does (for the speed law under Risk).
  Field(const OccupancyMap& map, const Aabb& region, double max_distance, bool unknown_as_occupied, bool cautious)
      : max_d_(max_distance) {
    res_ = map.resolution();
    for (int a = 0; a < 3; ++a) {
      lo_[a] = static_cast<long>(std::floor(region.min[a] / res_));
      const long hi = static_cast<long>(std::floor(region.max[a] / res_));
      n_[a] = hi - lo_[a] + 1;
    }
    const double cells = static_cast<double>(n_[0]) * static_cast<double>(n_[1]) * static_cast<double>(n_[2]);
    if (cells > 2e8)
      throw std::invalid_argument("build_roadmap: the mission region spans " + fmt(cells) +
                                  " voxels (limit 2e8); use a coarser map or fewer, closer waypoints");
    const std::size_t total = static_cast<std::size_t>(cells);
    prob_.assign(total, std::numeric_limits<float>::quiet_NaN());
    // Occupancy of every cell from one pass over the octree's leaves in the grid's box (a pruned
    // leaf fills the cells it covers): what OccupancyMap::probability() would return per cell.
    const auto tree = map.octree();
    std::vector<std::uint8_t> occupied(total, 0), known(total, 0);
    const octomap::point3d bmin(static_cast<float>((static_cast<double>(lo_[0]) + 0.5) * res_),
                                static_cast<float>((static_cast<double>(lo_[1]) + 0.5) * res_),
                                static_cast<float>((static_cast<double>(lo_[2]) + 0.5) * res_));
    const octomap::point3d bmax(static_cast<float>((static_cast<double>(lo_[0] + n_[0]) - 0.5) * res_),
                                static_cast<float>((static_cast<double>(lo_[1] + n_[1]) - 0.5) * res_),
                                static_cast<float>((static_cast<double>(lo_[2] + n_[2]) - 0.5) * res_));
    for (auto it = tree->begin_leafs_bbx(bmin, bmax), end = tree->end_leafs_bbx(); it != end; ++it) {
      const octomap::point3d c = it.getCoordinate();
      const double half = 0.5 * it.getSize();
      std::array<long, 3> a0, a1;
      for (int a = 0; a < 3; ++a) {
        a0[a] = std::max(0L, std::lround((c(a) - half) / res_) - lo_[a]);
        a1[a] = std::min(n_[a], std::lround((c(a) + half) / res_) - lo_[a]);
      }
      const float pr = static_cast<float>(it->getOccupancy());
      const std::uint8_t occ = tree->isNodeOccupied(*it) ? 1 : 0;
      for (long k = a0[2]; k < a1[2]; ++k)
        for (long j = a0[1]; j < a1[1]; ++j)
          for (long i = a0[0]; i < a1[0]; ++i) {
            const std::size_t q = index(i, j, k);
            prob_[q] = pr;
            occupied[q] = occ;
            known[q] = 1;
          }
    }
    // Distances between voxel centres to the nearest obstacle cell of the grid, clamped at
    // max_distance: an exact Euclidean distance transform (what dynamicEDT3D computes over the
    // same box in OccupancyMap::clearance(), at a fraction of its cost).
    std::vector<std::uint8_t> obstacle(total);
    for (std::size_t q = 0; q < total; ++q) obstacle[q] = occupied[q] | (unknown_as_occupied && !known[q]);
    dist_ = distance_transform(obstacle);
    if (cautious && !unknown_as_occupied) {
      for (std::size_t q = 0; q < total; ++q) obstacle[q] = occupied[q] | !known[q];
      dist_cautious_ = distance_transform(obstacle);
    }
    p_min_ = tree->getClampingThresMin();
    p_threshold_ = tree->getOccupancyThres();
  }

  /// Exact Euclidean distance transform of the obstacle cells (Felzenszwalb and Huttenlocher's
  /// lower envelope of parabolas, one pass per axis), in metres, clamped at max_d_.
  std::vector<float> distance_transform(const std::vector<std::uint8_t>& obstacle) const {
    const std::size_t total = obstacle.size();
    constexpr double kFar = 1e20;
    std::vector<double> d(total);
    for (std::size_t q = 0; q < total; ++q) d[q] = obstacle[q] ? 0.0 : kFar;
    const long nmax = std::max({n_[0], n_[1], n_[2]});
    std::vector<double> f(static_cast<std::size_t>(nmax)), out(static_cast<std::size_t>(nmax)), z(static_cast<std::size_t>(nmax) + 1);
    std::vector<long> v(static_cast<std::size_t>(nmax));
    auto pass = [&](long n, std::size_t first, std::size_t stride) {
      for (long i = 0; i < n; ++i) f[static_cast<std::size_t>(i)] = d[first + static_cast<std::size_t>(i) * stride];
      long k = 0;
      v[0] = 0;
      z[0] = -kFar;
      z[1] = kFar;
      for (long q = 1; q < n; ++q) {
        const double fq = f[static_cast<std::size_t>(q)] + static_cast<double>(q) * static_cast<double>(q);
        double sq;
        for (;;) {
          const long p = v[static_cast<std::size_t>(k)];
          sq = (fq - (f[static_cast<std::size_t>(p)] + static_cast<double>(p) * static_cast<double>(p))) / (2.0 * static_cast<double>(q - p));
          if (sq <= z[static_cast<std::size_t>(k)] && k > 0) --k;
          else break;
        }
        if (sq <= z[static_cast<std::size_t>(k)]) {  // k == 0: replace the first parabola
          v[0] = q;
          z[1] = kFar;
          continue;
        }
        ++k;
        v[static_cast<std::size_t>(k)] = q;
        z[static_cast<std::size_t>(k)] = sq;
        z[static_cast<std::size_t>(k) + 1] = kFar;
      }
      k = 0;
      for (long q = 0; q < n; ++q) {
        while (z[static_cast<std::size_t>(k) + 1] < static_cast<double>(q)) ++k;
        const long p = v[static_cast<std::size_t>(k)];
        const double dq = static_cast<double>(q - p);
        out[static_cast<std::size_t>(q)] = std::min(kFar, f[static_cast<std::size_t>(p)] + dq * dq);
      }
      for (long i = 0; i < n; ++i) d[first + static_cast<std::size_t>(i) * stride] = out[static_cast<std::size_t>(i)];
    };
    const std::size_t sx = 1, sy = static_cast<std::size_t>(n_[0]), sz = static_cast<std::size_t>(n_[0] * n_[1]);
    for (long k = 0; k < n_[2]; ++k)
      for (long j = 0; j < n_[1]; ++j) pass(n_[0], static_cast<std::size_t>(k) * sz + static_cast<std::size_t>(j) * sy, sx);
    for (long k = 0; k < n_[2]; ++k)
      for (long i = 0; i < n_[0]; ++i) pass(n_[1], static_cast<std::size_t>(k) * sz + static_cast<std::size_t>(i), sy);
    for (long j = 0; j < n_[1]; ++j)
      for (long i = 0; i < n_[0]; ++i) pass(n_[2], static_cast<std::size_t>(j) * sy + static_cast<std::size_t>(i), sz);
    std::vector<float> dist(total);
    for (std::size_t q = 0; q < total; ++q) dist[q] = static_cast<float>(std::min(std::sqrt(d[q]) * res_, max_d_));
    return dist;
  }

  double resolution() const { return res_; }
  double max_distance() const { return max_d_; }
  double clamp_min() const { return p_min_; }

  Eigen::Vector3d center(long i, long j, long k) const {
    return {(static_cast<double>(lo_[0] + i) + 0.5) * res_, (static_cast<double>(lo_[1] + j) + 0.5) * res_,
            (static_cast<double>(lo_[2] + k) + 0.5) * res_};
  }

  /// Cell indices of the voxel holding p; false outside the grid.
  bool cell(const Eigen::Vector3d& p, std::array<long, 3>& ijk) const {
    for (int a = 0; a < 3; ++a) {
      ijk[a] = static_cast<long>(std::floor(p[a] / res_)) - lo_[a];
      if (ijk[a] < 0 || ijk[a] >= n_[a]) return false;
    }
    return true;
  }
  bool inside(long i, long j, long k) const { return i >= 0 && j >= 0 && k >= 0 && i < n_[0] && j < n_[1] && k < n_[2]; }
  std::size_t index(long i, long j, long k) const {
    return static_cast<std::size_t>((k * n_[1] + j) * n_[0] + i);
  }

  /// Distance between voxel centres, trilinearly interpolated; NaN outside the grid.
  double distance(const Eigen::Vector3d& p) const { return interpolate(dist_, p); }
  /// Clearance to the nearest occupied or unknown voxel (the plain clearance without a cautious grid).
  double cautious_clearance(const Eigen::Vector3d& p) const {
    return (dist_cautious_.empty() ? distance(p) : interpolate(dist_cautious_, p)) - 0.5 * res_;
  }

  double interpolate(const std::vector<float>& grid, const Eigen::Vector3d& p) const {
    std::array<long, 3> i0;
    std::array<double, 3> f;
    for (int a = 0; a < 3; ++a) {
      const double g = p[a] / res_ - 0.5 - static_cast<double>(lo_[a]);
      const double fl = std::floor(g);
      i0[a] = static_cast<long>(fl);
      f[a] = g - fl;
      if (i0[a] < 0 || i0[a] + 1 >= n_[a]) return kNaN;
    }
    double acc = 0.0;
    for (int c = 0; c < 8; ++c) {
      const long i = i0[0] + (c & 1), j = i0[1] + ((c >> 1) & 1), k = i0[2] + ((c >> 2) & 1);
      const double w = ((c & 1) ? f[0] : 1.0 - f[0]) * (((c >> 1) & 1) ? f[1] : 1.0 - f[1]) * (((c >> 2) & 1) ? f[2] : 1.0 - f[2]);
      if (w == 0.0) continue;
      const float d = grid[index(i, j, k)];
      if (std::isnan(d)) return kNaN;
      acc += w * static_cast<double>(d);
    }
    return acc;
  }
  /// Clearance to the near face of the nearest occupied voxel (NaN outside the grid).
  double clearance(const Eigen::Vector3d& p) const { return distance(p) - 0.5 * res_; }
  /// The largest clearance the field can report.
  double clearance_cap() const { return max_d_ - 0.5 * res_; }

  /// Whether p's voxel was observed and is free.
  bool observed_free(const Eigen::Vector3d& p) const {
    std::array<long, 3> ijk;
    if (!cell(p, ijk)) return false;
    const float pr = prob_[index(ijk[0], ijk[1], ijk[2])];
    return !std::isnan(pr) && pr < p_threshold_;
  }

  /// Occupancy probability of cell (i, j, k): NaN for unknown.
  float probability(std::size_t idx) const { return prob_[idx]; }

  /// q(P) of roadmap.hpp with unknown-space risk u.
  double voxel_risk(float prob, double u) const {
    if (std::isnan(prob)) return u;
    const double p = prob;
    if (p <= 0.5) {
      const double span = 0.5 - p_min_;
      if (!(span > 0.0)) return 0.0;
      return u * std::clamp((p - p_min_) / span, 0.0, 1.0);
    }
    return std::clamp(u + (1.0 - u) * (2.0 * p - 1.0), 0.0, 1.0);
  }

  /// Calls f(index) for every voxel whose cube the ball (p, radius) touches.
  template <typename F>
  void for_ball_voxels(const Eigen::Vector3d& p, double radius, F&& f) const {
    std::array<long, 3> lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = static_cast<long>(std::floor((p[a] - radius) / res_)) - lo_[a];
      hi[a] = static_cast<long>(std::floor((p[a] + radius) / res_)) - lo_[a];
    }
    const double r2 = radius * radius;
    for (long k = lo[2]; k <= hi[2]; ++k)
      for (long j = lo[1]; j <= hi[1]; ++j)
        for (long i = lo[0]; i <= hi[0]; ++i) {
          if (!inside(i, j, k)) continue;
          const Eigen::Vector3d c = center(i, j, k);
          double d2 = 0.0;
          for (int a = 0; a < 3; ++a) {
            const double e = std::max(0.0, std::abs(p[a] - c[a]) - 0.5 * res_);
            d2 += e * e;
          }
          if (d2 <= r2) f(index(i, j, k));
        }
  }

 private:
  double res_ = 0.5;
  double max_d_ = 0.0;
  std::array<long, 3> lo_{}, n_{};
  std::vector<float> dist_, prob_, dist_cautious_;
  double p_min_ = 0.1192, p_threshold_ = 0.5;
};

// ----------------------------------------------------------------------------------------------
// The collision model
// ----------------------------------------------------------------------------------------------

/// Unknown-space risk u for the policy.
double unknown_risk(const RoadmapOptions& o) {
  switch (o.unknown_space) {
    case UnknownSpace::Risk: return o.unknown_probability;
    case UnknownSpace::Free: return 0.0;
    case UnknownSpace::Occupied: return 1.0;
  }
  return o.unknown_probability;
}

/// Distance along u from p to the first point where the vehicle would touch an obstacle
/// (clearance below the radius), searched up to t_max by sphere tracing; inf when none.
double probe(const Field& field, const Eigen::Vector3d& p, const Eigen::Vector3d& u, double radius, double t_max) {
  const double min_step = field.resolution() / 8.0;
  double t = 0.0, free_t = 0.0;
  while (t <= t_max) {
    const double c = field.clearance(p + t * u);
    if (!(c >= radius)) {  // blocked, or outside the field (unknown ground truth: count it as blocked)
      // Bisect between the last free and this blocked parameter.
      double a = free_t, b = t;
      for (int it = 0; it < 4 && b - a > 1e-3; ++it) {
        const double m = 0.5 * (a + b);
        const double cm = field.clearance(p + m * u);
        (cm >= radius ? a : b) = m;
      }
      return b;
    }
    free_t = t;
    // The interpolated field is at most sqrt(3)-Lipschitz: this step cannot jump over contact.
    t += std::max((c - radius) / kSqrt3, min_step);
  }
  return kInf;
}

/// Per-sample navigation term: sum over the two cross-track axes of both tails.
double sample_nav_probability(const Field& field, const Eigen::Vector3d& p, const Eigen::Vector3d& dir, double c,
                              const RoadmapOptions& o) {
  const double r = o.vehicle_radius_m;
  const double sigma_max = std::max(o.nav_sigma_m, o.nav_vertical_sigma_m);
  if (!(sigma_max > 0.0)) return 0.0;
  if ((c - r) / kSqrt3 >= kProbeSigmas * sigma_max) return 0.0;
  // Cross-track axes: horizontal h = normalise(z x dir), and w = dir x h.
  Eigen::Vector3d h = Eigen::Vector3d::UnitZ().cross(dir);
  if (h.norm() < 1e-9) h = Eigen::Vector3d::UnitX();
  h.normalize();
  Eigen::Vector3d w = dir.cross(h).normalized();
  double total = 0.0;
  for (const Eigen::Vector3d& axis : {h, w}) {
    const double horiz2 = axis.x() * axis.x() + axis.y() * axis.y();
    const double sigma = std::sqrt(o.nav_sigma_m * o.nav_sigma_m * horiz2 + o.nav_vertical_sigma_m * o.nav_vertical_sigma_m * axis.z() * axis.z());
    if (!(sigma > 0.0)) continue;
    const double t_max = kProbeSigmas * sigma;
    for (double s : {1.0, -1.0}) {
      const double e = probe(field, p, s * axis, r, t_max);
      if (std::isfinite(e)) total += normal_cdf(-e / sigma);
    }
  }
  return std::min(1.0, total);
}

/// The navigation term: samples at arc length i * spacing are grouped into segments of the
/// correlation length; the worst sample of a segment counts for it; segments are independent.
double nav_term(const std::vector<double>& p_nav, double spacing, double correlation_length) {
  double log_free = 0.0, worst = 0.0;
  long segment = -1;
  for (std::size_t i = 0; i < p_nav.size(); ++i) {
    // Sample i at arc length s lies in segment floor(s / L); a sample exactly on a boundary closes
    // the segment before it (an edge of exactly k L has k segments).
    const double s = static_cast<double>(i) * spacing;
    const long seg = std::max(0L, static_cast<long>(std::ceil(s / correlation_length - 1e-9)) - 1);
    if (seg != segment) {
      if (segment >= 0) log_free += std::log1p(-std::min(1.0, worst));
      segment = seg;
      worst = 0.0;
    }
    worst = std::max(worst, p_nav[i]);
  }
  if (segment >= 0) log_free += std::log1p(-std::min(1.0, worst));
  return -std::expm1(log_free);
}

/// The map term: hidden obstacles are met at rate q / hazard_length per metre, q the largest
/// voxel risk the vehicle's ball touches (taken over each interval's two end samples).
double map_term(const std::vector<double>& q, double spacing, double hazard_length) {
  double h = 0.0;
  for (std::size_t i = 0; i + 1 < q.size(); ++i) h += std::max(q[i], q[i + 1]) * spacing;
  if (q.size() == 1) h = 0.0;
  return -std::expm1(-h / hazard_length);
}

double combine(double p_nav, double p_map) { return 1.0 - (1.0 - p_nav) * (1.0 - p_map); }

double speed(double c, const RoadmapOptions& o) {
  const double lo = o.vehicle_radius_m + o.margin_m;
  const double span = o.critical_clearance_m - lo;
  const double f = span > 0.0 ? std::clamp((c - lo) / span, 0.0, 1.0) : 1.0;
  return o.slow_speed_mps + (o.cruise_speed_mps - o.slow_speed_mps) * f;
}

/// Evaluates the straight edge a-b. Returns false when it is not free for the vehicle.
bool evaluate_edge(const Field& field, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const RoadmapOptions& o,
                   double spacing_cap, RoadmapEdge& e) {
  const Eigen::Vector3d d = b - a;
  const double len = d.norm();
  e.length_m = len;
  const std::size_t intervals = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(len / spacing_cap - 1e-9)));
  const double spacing = len / static_cast<double>(intervals);
  const Eigen::Vector3d dir = len > 0.0 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitX();
  const double need = o.vehicle_radius_m + o.margin_m;
  const double u = unknown_risk(o);
  std::vector<double> c(intervals + 1), p_nav(intervals + 1), q(intervals + 1), c_slow(intervals + 1);
  std::vector<std::size_t> unknown;
  double min_c = kInf;
  for (std::size_t i = 0; i <= intervals; ++i) {
    const Eigen::Vector3d p = a + (static_cast<double>(i) * spacing) * dir;
    c[i] = std::min(field.clearance(p), field.clearance_cap());
    if (!(c[i] >= need)) {
      e.min_clearance_m = std::isnan(c[i]) ? 0.0 : c[i];
      e.samples = i + 1;
      return false;
    }
    min_c = std::min(min_c, c[i]);
    c_slow[i] = std::min(c[i], std::max(0.0, field.cautious_clearance(p)));
    double worst = 0.0;
    field.for_ball_voxels(p, o.vehicle_radius_m, [&](std::size_t idx) {
      const float pr = field.probability(idx);
      if (std::isnan(pr)) unknown.push_back(idx);
      worst = std::max(worst, field.voxel_risk(pr, u));
    });
    q[i] = worst;
  }
  for (std::size_t i = 0; i <= intervals; ++i)
    p_nav[i] = sample_nav_probability(field, a + (static_cast<double>(i) * spacing) * dir, dir, c[i], o);
  double time = 0.0;
  for (std::size_t i = 0; i < intervals; ++i) time += spacing / speed(0.5 * (c_slow[i] + c_slow[i + 1]), o);
  std::sort(unknown.begin(), unknown.end());
  unknown.erase(std::unique(unknown.begin(), unknown.end()), unknown.end());
  e.min_clearance_m = min_c;
  e.travel_time_s = time;
  e.samples = intervals + 1;
  e.unknown_voxels = unknown.size();
  e.nav_probability = nav_term(p_nav, spacing, o.nav_correlation_length_m);
  e.map_probability = map_term(q, spacing, o.unknown_hazard_length_m);
  e.collision_probability = combine(e.nav_probability, e.map_probability);
  return true;
}

// ----------------------------------------------------------------------------------------------
// Critical waypoints in narrow passages
// ----------------------------------------------------------------------------------------------

struct Candidate {
  Eigen::Vector3d p;
  double c;
};

/// Distance along the horizontal unit vector u to the first occupied voxel (field distance below
/// one voxel), up to t_max; inf when none.
double ray_to_obstacle(const Field& field, const Eigen::Vector3d& p, const Eigen::Vector3d& u, double t_max) {
  const double res = field.resolution();
  double t = 0.0;
  while (t <= t_max) {
    const double d = field.distance(p + t * u);
    if (std::isnan(d)) return kInf;
    if (d <= res) return t;
    t += std::max((d - res) / kSqrt3, res / 4.0);
  }
  return kInf;
}

std::vector<Candidate> passage_points(const Field& field, const Aabb& box, const RoadmapOptions& o, std::size_t& tested) {
  const double h = o.critical_grid_m;
  const double need = o.vehicle_radius_m + o.margin_m;
  const double cc = o.critical_clearance_m;
  const double delta = 0.1 * h;
  const std::array<Eigen::Vector3d, 4> axes = {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                               Eigen::Vector3d(M_SQRT1_2, M_SQRT1_2, 0), Eigen::Vector3d(M_SQRT1_2, -M_SQRT1_2, 0)};
  auto count = [h](double lo, double hi) { return static_cast<long>(std::floor((hi - lo) / h + 1e-9)) + 1; };
  const long nx = count(box.min.x(), box.max.x()), ny = count(box.min.y(), box.max.y()), nz = count(box.min.z(), box.max.z());
  std::vector<Candidate> out;
  tested = 0;
  for (long k = 0; k < nz; ++k)
    for (long j = 0; j < ny; ++j)
      for (long i = 0; i < nx; ++i) {
        const Eigen::Vector3d p(box.min.x() + static_cast<double>(i) * h, box.min.y() + static_cast<double>(j) * h,
                                box.min.z() + static_cast<double>(k) * h);
        ++tested;
        const double c = field.clearance(p);
        if (!(c > need && c < cc)) continue;
        // Only where the map has seen free water (unless unknown space is declared free): a point
        // in unknown space may lie inside a structure whose walls the survey did not see.
        if (o.unknown_space != UnknownSpace::Free && !field.observed_free(p)) continue;
        bool passage = false;
        for (const Eigen::Vector3d& ax : axes) {
          const double cp = field.clearance(p + h * ax), cm = field.clearance(p - h * ax);
          if (std::isnan(cp) || std::isnan(cm)) continue;
          const bool ridge = (c >= cm - 1e-9 && c > cp + delta) || (c >= cp - 1e-9 && c > cm + delta);
          if (!ridge) continue;
          // Obstacles on both sides along this line, within twice the critical clearance.
          const double wp = ray_to_obstacle(field, p, ax, 2.0 * cc), wm = ray_to_obstacle(field, p, -ax, 2.0 * cc);
          if (std::isfinite(wp) && std::isfinite(wm)) {
            passage = true;
            break;
          }
        }
        if (passage) out.push_back({p, c});
      }
  return out;
}

}  // namespace

// ----------------------------------------------------------------------------------------------
// Public helpers
// ----------------------------------------------------------------------------------------------

const char* to_string(WaypointKind kind) {
  switch (kind) {
    case WaypointKind::Start: return "start";
    case WaypointKind::Goal: return "goal";
    case WaypointKind::Inspection: return "inspection";
    case WaypointKind::Critical: return "critical";
  }
  return "critical";
}

const char* to_string(UnknownSpace policy) {
  switch (policy) {
    case UnknownSpace::Risk: return "risk";
    case UnknownSpace::Free: return "free";
    case UnknownSpace::Occupied: return "occupied";
  }
  return "risk";
}

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

RoadmapError::RoadmapError(std::string waypoint, const std::string& message)
    : std::runtime_error(message), waypoint_(std::move(waypoint)) {}

void MissionSpec::validate() const {
  if (!start.allFinite()) throw std::invalid_argument("mission.start: expected a finite position");
  if (!goal.allFinite()) throw std::invalid_argument("mission.goal: expected a finite position");
  std::set<std::string> seen = {"start", "goal"};
  auto check = [&](const std::string& what, const std::string& name, const Eigen::Vector3d& p) {
    if (!ppddl_name(name))
      throw std::invalid_argument(what + ": '" + name + "' is not a PPDDL name (a letter, then letters, digits, '_' or '-')");
    if (!seen.insert(lower(name)).second)
      throw std::invalid_argument(what + ": the name '" + name + "' is used twice (names are case-insensitive; 'start' and 'goal' are reserved)");
    if (!p.allFinite()) throw std::invalid_argument(what + " '" + name + "': expected a finite position");
  };
  for (std::size_t i = 0; i < targets.size(); ++i) {
    check("mission.targets[" + std::to_string(i) + "]", targets[i].name, targets[i].position);
    if (!(targets[i].duration_s >= 0.0) || !std::isfinite(targets[i].duration_s))
      throw std::invalid_argument("mission.targets[" + std::to_string(i) + "].duration_s: expected a finite number >= 0");
  }
  for (std::size_t i = 0; i < critical_waypoints.size(); ++i)
    check("mission.critical_waypoints[" + std::to_string(i) + "]", critical_waypoints[i].name, critical_waypoints[i].position);
}

void RoadmapOptions::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string("RoadmapOptions.") + name + ": expected a finite number > 0, got " + fmt(v));
  };
  auto nonneg = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string("RoadmapOptions.") + name + ": expected a finite number >= 0, got " + fmt(v));
  };
  positive(vehicle_radius_m, "vehicle_radius_m");
  nonneg(margin_m, "margin_m");
  positive(critical_clearance_m, "critical_clearance_m");
  if (critical_clearance_m <= vehicle_radius_m + margin_m)
    throw std::invalid_argument("RoadmapOptions.critical_clearance_m: expected more than vehicle_radius_m + margin_m (" +
                                fmt(vehicle_radius_m + margin_m) + "), got " + fmt(critical_clearance_m));
  positive(max_edge_length_m, "max_edge_length_m");
  nonneg(nav_sigma_m, "nav_sigma_m");
  nonneg(nav_vertical_sigma_m, "nav_vertical_sigma_m");
  positive(nav_correlation_length_m, "nav_correlation_length_m");
  positive(unknown_hazard_length_m, "unknown_hazard_length_m");
  if (!(unknown_probability >= 0.0 && unknown_probability <= 1.0))
    throw std::invalid_argument("RoadmapOptions.unknown_probability: expected a number in [0, 1], got " + fmt(unknown_probability));
  positive(cruise_speed_mps, "cruise_speed_mps");
  positive(slow_speed_mps, "slow_speed_mps");
  if (slow_speed_mps > cruise_speed_mps)
    throw std::invalid_argument("RoadmapOptions.slow_speed_mps: expected at most cruise_speed_mps (" + fmt(cruise_speed_mps) + "), got " + fmt(slow_speed_mps));
  positive(critical_grid_m, "critical_grid_m");
  nonneg(critical_suppression_m, "critical_suppression_m");
  nonneg(sample_spacing_m, "sample_spacing_m");
}

double collision_probability(const std::vector<double>& clearance_m, double spacing_m, bool two_sided,
                             const std::vector<double>& unknown_q, const RoadmapOptions& options) {
  options.validate();
  if (unknown_q.size() != clearance_m.size())
    throw std::invalid_argument("collision_probability: clearance_m and unknown_q must have the same length");
  if (!(spacing_m > 0.0)) throw std::invalid_argument("collision_probability: spacing_m must be > 0");
  std::vector<double> p_nav(clearance_m.size());
  const double sigma = options.nav_sigma_m;
  for (std::size_t i = 0; i < clearance_m.size(); ++i) {
    const double e = clearance_m[i] - options.vehicle_radius_m;
    if (e <= 0.0) {
      p_nav[i] = 1.0;
    } else if (sigma > 0.0) {
      p_nav[i] = std::min(1.0, (two_sided ? 2.0 : 1.0) * normal_cdf(-e / sigma));
    }
  }
  return combine(nav_term(p_nav, spacing_m, options.nav_correlation_length_m),
                 map_term(unknown_q, spacing_m, options.unknown_hazard_length_m));
}

int Roadmap::find(const std::string& name) const {
  const std::string key = lower(name);
  for (std::size_t i = 0; i < waypoints.size(); ++i)
    if (lower(waypoints[i].name) == key) return static_cast<int>(i);
  return -1;
}

std::size_t Roadmap::num_critical() const {
  return static_cast<std::size_t>(std::count_if(waypoints.begin(), waypoints.end(), [](const RoadmapWaypoint& w) { return w.kind == WaypointKind::Critical; }));
}
std::size_t Roadmap::num_automatic() const {
  return static_cast<std::size_t>(std::count_if(waypoints.begin(), waypoints.end(), [](const RoadmapWaypoint& w) { return w.automatic; }));
}
std::vector<std::size_t> Roadmap::incident(std::size_t i) const {
  std::vector<std::size_t> out;
  for (std::size_t e = 0; e < edges.size(); ++e)
    if (edges[e].a == i || edges[e].b == i) out.push_back(e);
  return out;
}

// ----------------------------------------------------------------------------------------------
// build_roadmap
// ----------------------------------------------------------------------------------------------

Roadmap build_roadmap(const OccupancyMap& map, const MissionSpec& mission, const RoadmapOptions& options) {
  options.validate();
  mission.validate();
  Roadmap rm;
  rm.options = options;
  const double res = map.resolution();
  rm.stats.resolution_m = res;
  const RoadmapOptions& o = options;
  const double need = o.vehicle_radius_m + o.margin_m;

  // Fixed waypoints.
  auto add = [&](std::string name, WaypointKind kind, const Eigen::Vector3d& p) -> RoadmapWaypoint& {
    RoadmapWaypoint w;
    w.name = std::move(name);
    w.kind = kind;
    w.position = p;
    rm.waypoints.push_back(w);
    return rm.waypoints.back();
  };
  add("start", WaypointKind::Start, mission.start);
  add("goal", WaypointKind::Goal, mission.goal);
  for (const InspectionSpec& t : mission.targets) {
    RoadmapWaypoint& w = add(t.name, WaypointKind::Inspection, t.position);
    w.required = t.required;
    w.inspection_time_s = t.duration_s;
  }
  for (const NamedWaypoint& c : mission.critical_waypoints) add(c.name, WaypointKind::Critical, c.position);
  const std::size_t fixed = rm.waypoints.size();

  // The region: the fixed waypoints' bounding box, grown by what the passage search and the
  // probes look at, plus the distance-field range (obstacles outside the transform's box are not
  // seen by it).
  Aabb hull;
  for (const RoadmapWaypoint& w : rm.waypoints) hull.extend(w.position);
  const double sigma_max = std::max(o.nav_sigma_m, o.nav_vertical_sigma_m);
  const double max_d = std::max(o.critical_clearance_m, need + kProbeSigmas * kSqrt3 * sigma_max) + 2.0 * res;
  const double grow_h = (o.find_critical ? 3.0 * o.critical_clearance_m + o.critical_grid_m : 0.0) + kProbeSigmas * sigma_max + max_d + res;
  const double grow_v = o.critical_grid_m + kProbeSigmas * sigma_max + max_d + res;
  Aabb region = hull;
  region.min -= Eigen::Vector3d(grow_h, grow_h, grow_v);
  region.max += Eigen::Vector3d(grow_h, grow_h, grow_v);

  auto t0 = Clock::now();
  const Field field(map, region, max_d, o.unknown_space == UnknownSpace::Occupied, o.unknown_space == UnknownSpace::Risk);
  rm.stats.clearance_s = seconds_since(t0);

  for (RoadmapWaypoint& w : rm.waypoints) {
    const double c = field.clearance(w.position);
    w.clearance_m = std::isnan(c) ? 0.0 : std::min(c, field.clearance_cap());
    if (!(c >= need)) {
      const std::string what = w.kind == WaypointKind::Inspection ? "target '" + w.name + "'" : "waypoint '" + w.name + "'";
      throw RoadmapError(w.name, what + " at " + fmt_point(w.position) + " is not free for the vehicle: clearance " +
                                     fmt(w.clearance_m) + " m < vehicle radius + margin " + fmt(need) + " m" +
                                     (o.unknown_space == UnknownSpace::Occupied ? " (unknown space counts as occupied)" : ""));
    }
  }

  // Critical waypoints in narrow passages.
  t0 = Clock::now();
  if (o.find_critical) {
    Aabb box = hull;
    box.min.head<2>() -= Eigen::Vector2d::Constant(o.critical_clearance_m);
    box.max.head<2>() += Eigen::Vector2d::Constant(o.critical_clearance_m);
    std::vector<Candidate> cand = passage_points(field, box, o, rm.stats.candidates);
    rm.stats.passage_points = cand.size();
    // Widest first; ties by position, so the result does not depend on the scan order.
    std::sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) {
      if (a.c != b.c) return a.c > b.c;
      for (int k = 0; k < 3; ++k)
        if (a.p[k] != b.p[k]) return a.p[k] < b.p[k];
      return false;
    });
    const double radius = o.critical_suppression_m > 0.0 ? o.critical_suppression_m : o.critical_clearance_m;
    std::vector<Eigen::Vector3d> kept;
    for (const RoadmapWaypoint& w : rm.waypoints) kept.push_back(w.position);
    std::set<std::string> names;
    for (const RoadmapWaypoint& w : rm.waypoints) names.insert(lower(w.name));
    std::size_t counter = 0;
    for (const Candidate& c : cand) {
      if (o.max_critical > 0 && rm.waypoints.size() - fixed >= o.max_critical) break;
      bool suppressed = false;
      for (const Eigen::Vector3d& k : kept)
        if ((k - c.p).norm() < radius) {
          suppressed = true;
          break;
        }
      if (suppressed) continue;
      std::string name;
      do name = "passage_" + std::to_string(++counter);
      while (names.count(name));
      names.insert(name);
      RoadmapWaypoint& w = add(name, WaypointKind::Critical, c.p);
      w.automatic = true;
      w.clearance_m = std::min(c.c, field.clearance_cap());
      kept.push_back(c.p);
    }
  }
  rm.stats.critical_s = seconds_since(t0);

  // Edges.
  t0 = Clock::now();
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t a = 0; a < rm.waypoints.size(); ++a)
    for (std::size_t b = a + 1; b < rm.waypoints.size(); ++b)
      if ((rm.waypoints[a].position - rm.waypoints[b].position).norm() <= o.max_edge_length_m) pairs.emplace_back(a, b);
  rm.stats.pairs_tested = pairs.size();
  const double spacing_cap = o.sample_spacing_m > 0.0 ? std::min(o.sample_spacing_m, 0.5 * res) : 0.5 * res;
  std::vector<RoadmapEdge> result(pairs.size());
  std::vector<char> ok(pairs.size(), 0);
  detail::parallel_for(pairs.size(), o.threads, 4, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      RoadmapEdge& e = result[i];
      e.a = pairs[i].first;
      e.b = pairs[i].second;
      ok[i] = evaluate_edge(field, rm.waypoints[e.a].position, rm.waypoints[e.b].position, o, spacing_cap, e) ? 1 : 0;
    }
  });
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (ok[i]) rm.edges.push_back(result[i]);
    else ++rm.stats.edges_blocked;
  }
  rm.stats.edges_s = seconds_since(t0);

  // Reachability from the start.
  auto reachable = [&] {
    std::vector<std::vector<std::size_t>> adj(rm.waypoints.size());
    for (const RoadmapEdge& e : rm.edges) {
      adj[e.a].push_back(e.b);
      adj[e.b].push_back(e.a);
    }
    std::vector<char> seen(rm.waypoints.size(), 0);
    std::queue<std::size_t> q;
    q.push(0);
    seen[0] = 1;
    while (!q.empty()) {
      const std::size_t v = q.front();
      q.pop();
      for (std::size_t w : adj[v])
        if (!seen[w]) {
          seen[w] = 1;
          q.push(w);
        }
    }
    return seen;
  };
  std::vector<char> seen = reachable();
  for (std::size_t i = 0; i < rm.waypoints.size(); ++i) {
    if (seen[i]) continue;
    const RoadmapWaypoint& w = rm.waypoints[i];
    const std::size_t degree = rm.incident(i).size();
    const std::string why = " at " + fmt_point(w.position) + " cannot be reached from the start: no collision-free path (" +
                            std::to_string(degree) + " free edge" + (degree == 1 ? "" : "s") + " within " +
                            fmt(o.max_edge_length_m) + " m, none leading to the start)";
    if (w.kind == WaypointKind::Goal) throw RoadmapError(w.name, "the goal" + why);
    if (w.kind == WaypointKind::Inspection && w.required) throw RoadmapError(w.name, "target '" + w.name + "'" + why);
    if (w.kind == WaypointKind::Inspection)
      rm.stats.warnings.push_back("optional target '" + w.name + "'" + why + "; dropped");
  }
  // Drop unreachable waypoints (optional targets, critical waypoints in closed pockets) and
  // renumber the edges.
  std::vector<long> remap(rm.waypoints.size(), -1);
  std::vector<RoadmapWaypoint> kept;
  for (std::size_t i = 0; i < rm.waypoints.size(); ++i)
    if (seen[i]) {
      remap[i] = static_cast<long>(kept.size());
      kept.push_back(rm.waypoints[i]);
    }
  std::vector<RoadmapEdge> kept_edges;
  for (RoadmapEdge e : rm.edges) {
    if (remap[e.a] < 0 || remap[e.b] < 0) continue;
    e.a = static_cast<std::size_t>(remap[e.a]);
    e.b = static_cast<std::size_t>(remap[e.b]);
    kept_edges.push_back(e);
  }
  rm.waypoints = std::move(kept);
  rm.edges = std::move(kept_edges);
  return rm;
}

// ----------------------------------------------------------------------------------------------
// JSON
// ----------------------------------------------------------------------------------------------

namespace {

std::string kind_name(WaypointKind k) { return to_string(k); }

WaypointKind parse_kind(const std::string& s) {
  if (s == "start") return WaypointKind::Start;
  if (s == "goal") return WaypointKind::Goal;
  if (s == "inspection") return WaypointKind::Inspection;
  if (s == "critical") return WaypointKind::Critical;
  throw std::invalid_argument("roadmap JSON: waypoint kind '" + s + "' (expected start, goal, inspection or critical)");
}

UnknownSpace parse_policy(const std::string& s) {
  if (s == "risk") return UnknownSpace::Risk;
  if (s == "free") return UnknownSpace::Free;
  if (s == "occupied") return UnknownSpace::Occupied;
  throw std::invalid_argument("roadmap JSON: unknown_space '" + s + "' (expected risk, free or occupied)");
}

json::Value point_json(const Eigen::Vector3d& p) {
  json::Value v = json::Value::array();
  for (int k = 0; k < 3; ++k) v.push(json::Value(p[k]));
  return v;
}

Eigen::Vector3d point_from(const json::Value& v, const std::string& what) {
  if (!v.is_array() || v.size() != 3) throw std::invalid_argument("roadmap JSON: " + what + ": expected [x, y, z]");
  return {v.at(0).number(what), v.at(1).number(what), v.at(2).number(what)};
}

}  // namespace

std::string Roadmap::to_json() const {
  using json::Value;
  Value root = Value::object();
  root.set("format", Value("riskplan-roadmap"));
  root.set("version", Value(1.0));
  root.set("resolution_m", Value(stats.resolution_m));
  Value opt = Value::object();
  opt.set("vehicle_radius_m", Value(options.vehicle_radius_m));
  opt.set("margin_m", Value(options.margin_m));
  opt.set("critical_clearance_m", Value(options.critical_clearance_m));
  opt.set("max_edge_length_m", Value(options.max_edge_length_m));
  opt.set("nav_sigma_m", Value(options.nav_sigma_m));
  opt.set("nav_vertical_sigma_m", Value(options.nav_vertical_sigma_m));
  opt.set("nav_correlation_length_m", Value(options.nav_correlation_length_m));
  opt.set("unknown_space", Value(std::string(to_string(options.unknown_space))));
  opt.set("unknown_probability", Value(options.unknown_probability));
  opt.set("unknown_hazard_length_m", Value(options.unknown_hazard_length_m));
  opt.set("cruise_speed_mps", Value(options.cruise_speed_mps));
  opt.set("slow_speed_mps", Value(options.slow_speed_mps));
  opt.set("find_critical", Value(options.find_critical));
  opt.set("critical_grid_m", Value(options.critical_grid_m));
  opt.set("critical_suppression_m", Value(options.critical_suppression_m));
  opt.set("max_critical", Value(static_cast<double>(options.max_critical)));
  opt.set("sample_spacing_m", Value(options.sample_spacing_m));
  root.set("options", opt);
  Value wps = Value::array();
  for (const RoadmapWaypoint& w : waypoints) {
    Value v = Value::object();
    v.set("name", Value(w.name));
    v.set("kind", Value(kind_name(w.kind)));
    v.set("position", point_json(w.position));
    v.set("clearance_m", Value(w.clearance_m));
    v.set("automatic", Value(w.automatic));
    v.set("required", Value(w.required));
    v.set("inspection_time_s", Value(w.inspection_time_s));
    wps.push(v);
  }
  root.set("waypoints", wps);
  Value es = Value::array();
  for (const RoadmapEdge& e : edges) {
    Value v = Value::object();
    v.set("a", Value(waypoints.at(e.a).name));
    v.set("b", Value(waypoints.at(e.b).name));
    v.set("length_m", Value(e.length_m));
    v.set("min_clearance_m", Value(e.min_clearance_m));
    v.set("travel_time_s", Value(e.travel_time_s));
    v.set("collision_probability", Value(e.collision_probability));
    v.set("nav_probability", Value(e.nav_probability));
    v.set("map_probability", Value(e.map_probability));
    v.set("samples", Value(static_cast<double>(e.samples)));
    v.set("unknown_voxels", Value(static_cast<double>(e.unknown_voxels)));
    es.push(v);
  }
  root.set("edges", es);
  Value st = Value::object();
  st.set("candidates", Value(static_cast<double>(stats.candidates)));
  st.set("passage_points", Value(static_cast<double>(stats.passage_points)));
  st.set("pairs_tested", Value(static_cast<double>(stats.pairs_tested)));
  st.set("edges_blocked", Value(static_cast<double>(stats.edges_blocked)));
  st.set("clearance_s", Value(stats.clearance_s));
  st.set("critical_s", Value(stats.critical_s));
  st.set("edges_s", Value(stats.edges_s));
  Value warn = Value::array();
  for (const std::string& w : stats.warnings) warn.push(Value(w));
  st.set("warnings", warn);
  root.set("stats", st);
  return root.dump(2) + "\n";
}

Roadmap Roadmap::from_json(const std::string& text) {
  const json::Value root = json::parse(text);
  if (!root.is_object()) throw std::invalid_argument("roadmap JSON: expected an object");
  if (!root.has("format") || root.at("format").string("format") != "riskplan-roadmap")
    throw std::invalid_argument("roadmap JSON: expected \"format\": \"riskplan-roadmap\"");
  if (root.at("version").number("version") != 1.0) throw std::invalid_argument("roadmap JSON: expected version 1");
  Roadmap rm;
  rm.stats.resolution_m = root.at("resolution_m").number("resolution_m");
  if (root.has("options")) {
    const json::Value& o = root.at("options");
    auto num = [&](const char* k, double& out) {
      if (o.has(k)) out = o.at(k).number(std::string("options.") + k);
    };
    num("vehicle_radius_m", rm.options.vehicle_radius_m);
    num("margin_m", rm.options.margin_m);
    num("critical_clearance_m", rm.options.critical_clearance_m);
    num("max_edge_length_m", rm.options.max_edge_length_m);
    num("nav_sigma_m", rm.options.nav_sigma_m);
    num("nav_vertical_sigma_m", rm.options.nav_vertical_sigma_m);
    num("nav_correlation_length_m", rm.options.nav_correlation_length_m);
    num("unknown_probability", rm.options.unknown_probability);
    num("unknown_hazard_length_m", rm.options.unknown_hazard_length_m);
    num("cruise_speed_mps", rm.options.cruise_speed_mps);
    num("slow_speed_mps", rm.options.slow_speed_mps);
    num("critical_grid_m", rm.options.critical_grid_m);
    num("critical_suppression_m", rm.options.critical_suppression_m);
    num("sample_spacing_m", rm.options.sample_spacing_m);
    if (o.has("max_critical")) rm.options.max_critical = static_cast<std::size_t>(o.at("max_critical").number("options.max_critical"));
    if (o.has("unknown_space")) rm.options.unknown_space = parse_policy(o.at("unknown_space").string("options.unknown_space"));
    if (o.has("find_critical")) rm.options.find_critical = o.at("find_critical").boolean("options.find_critical");
    rm.options.validate();
  }
  const json::Value& wps = root.at("waypoints");
  if (!wps.is_array()) throw std::invalid_argument("roadmap JSON: waypoints: expected a list");
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < wps.size(); ++i) {
    const json::Value& v = wps.at(i);
    const std::string where = "waypoints[" + std::to_string(i) + "]";
    RoadmapWaypoint w;
    w.name = v.at("name").string(where + ".name");
    if (!ppddl_name(w.name)) throw std::invalid_argument("roadmap JSON: " + where + ".name: '" + w.name + "' is not a PPDDL name");
    w.kind = parse_kind(v.at("kind").string(where + ".kind"));
    w.position = point_from(v.at("position"), where + ".position");
    w.clearance_m = v.at("clearance_m").number(where + ".clearance_m");
    if (v.has("automatic")) w.automatic = v.at("automatic").boolean(where + ".automatic");
    if (v.has("required")) w.required = v.at("required").boolean(where + ".required");
    if (v.has("inspection_time_s")) w.inspection_time_s = v.at("inspection_time_s").number(where + ".inspection_time_s");
    if (!index.emplace(lower(w.name), i).second) throw std::invalid_argument("roadmap JSON: " + where + ": duplicate name '" + w.name + "'");
    rm.waypoints.push_back(w);
  }
  if (rm.find("start") != 0 || rm.waypoints[0].kind != WaypointKind::Start)
    throw std::invalid_argument("roadmap JSON: the first waypoint must be 'start' of kind start");
  const int g = rm.find("goal");
  if (g < 0 || rm.waypoints[static_cast<std::size_t>(g)].kind != WaypointKind::Goal)
    throw std::invalid_argument("roadmap JSON: no waypoint 'goal' of kind goal");
  const json::Value& es = root.at("edges");
  if (!es.is_array()) throw std::invalid_argument("roadmap JSON: edges: expected a list");
  for (std::size_t i = 0; i < es.size(); ++i) {
    const json::Value& v = es.at(i);
    const std::string where = "edges[" + std::to_string(i) + "]";
    RoadmapEdge e;
    auto endpoint = [&](const char* k) {
      const std::string n = v.at(k).string(where + "." + k);
      auto it = index.find(lower(n));
      if (it == index.end()) throw std::invalid_argument("roadmap JSON: " + where + "." + k + ": unknown waypoint '" + n + "'");
      return it->second;
    };
    e.a = endpoint("a");
    e.b = endpoint("b");
    if (e.a == e.b) throw std::invalid_argument("roadmap JSON: " + where + ": an edge needs two different waypoints");
    e.length_m = v.at("length_m").number(where + ".length_m");
    e.min_clearance_m = v.at("min_clearance_m").number(where + ".min_clearance_m");
    e.travel_time_s = v.at("travel_time_s").number(where + ".travel_time_s");
    e.collision_probability = v.at("collision_probability").number(where + ".collision_probability");
    if (!(e.collision_probability >= 0.0 && e.collision_probability <= 1.0))
      throw std::invalid_argument("roadmap JSON: " + where + ".collision_probability: expected a number in [0, 1]");
    if (!(e.travel_time_s >= 0.0)) throw std::invalid_argument("roadmap JSON: " + where + ".travel_time_s: expected a number >= 0");
    if (v.has("nav_probability")) e.nav_probability = v.at("nav_probability").number(where + ".nav_probability");
    if (v.has("map_probability")) e.map_probability = v.at("map_probability").number(where + ".map_probability");
    if (v.has("samples")) e.samples = static_cast<std::size_t>(v.at("samples").number(where + ".samples"));
    if (v.has("unknown_voxels")) e.unknown_voxels = static_cast<std::size_t>(v.at("unknown_voxels").number(where + ".unknown_voxels"));
    rm.edges.push_back(e);
  }
  if (root.has("stats")) {
    const json::Value& s = root.at("stats");
    auto count = [&](const char* k, std::size_t& out) {
      if (s.has(k)) out = static_cast<std::size_t>(s.at(k).number(std::string("stats.") + k));
    };
    auto secs = [&](const char* k, double& out) {
      if (s.has(k)) out = s.at(k).number(std::string("stats.") + k);
    };
    count("candidates", rm.stats.candidates);
    count("passage_points", rm.stats.passage_points);
    count("pairs_tested", rm.stats.pairs_tested);
    count("edges_blocked", rm.stats.edges_blocked);
    secs("clearance_s", rm.stats.clearance_s);
    secs("critical_s", rm.stats.critical_s);
    secs("edges_s", rm.stats.edges_s);
    if (s.has("warnings"))
      for (std::size_t i = 0; i < s.at("warnings").size(); ++i) rm.stats.warnings.push_back(s.at("warnings").at(i).string("stats.warnings"));
  }
  return rm;
}

namespace {
std::atomic<unsigned> temp_counter{0};
}

void Roadmap::save(const std::string& path) const {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error(path + ": cannot save: the directory " + dir.string() + " does not exist");
  const fs::path tmp = dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(temp_counter.fetch_add(1)));
  const std::string text = to_json();
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
    out << text;
    out.flush();
    if (!out.good()) {
      fs::remove(tmp, ec);
      throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
    }
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    fs::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot replace the file: " + why);
  }
}

Roadmap Roadmap::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return from_json(ss.str());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace riskplan::mapping
