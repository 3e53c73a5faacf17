// OBJ and STL readers. Numbers are read with std::from_chars (locale-independent).
#include "riskplan/mapping/mesh.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

#include "riskplan/mapping/errors.hpp"

namespace riskplan::mapping {
namespace {

std::string read_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw MeshError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  std::string data;
  char buf[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f);
    data.append(buf, n);
    if (n < sizeof buf) break;
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) throw MeshError(path, 0, std::string("cannot read: ") + std::strerror(err));
  return data;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string shown(std::string_view tok) {
  std::string s(tok.substr(0, 40));
  for (char& c : s)
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  return "'" + s + (tok.size() > 40 ? "...'" : "'");
}

/// Splits a line into whitespace-separated tokens.
void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t b = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
}

bool parse_double(std::string_view tok, double& v) {
  if (!tok.empty() && tok[0] == '+') tok.remove_prefix(1);
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  return r.ec == std::errc() && r.ptr == tok.data() + tok.size();
}

double number(std::string_view tok, const std::string& file, std::size_t line, const char* what) {
  double v = 0.0;
  if (!parse_double(tok, v)) throw MeshError(file, line, std::string("expected a number (") + what + "), got " + shown(tok));
  if (!std::isfinite(v)) throw MeshError(file, line, std::string("expected a finite number (") + what + "), got " + shown(tok));
  return v;
}

/// Iterates the lines of a text buffer with 1-based numbers; handles \n and \r\n.
class Lines {
 public:
  explicit Lines(const std::string& text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t e = text_.find('\n', pos_);
    if (e == std::string::npos) e = text_.size();
    line = std::string_view(text_).substr(pos_, e - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = e + 1;
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }

 private:
  const std::string& text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

TriangleMesh parse_obj(const std::string& text, const std::string& file) {
  TriangleMesh mesh;
  Lines lines(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  std::vector<std::uint32_t> face;
  while (lines.next(line)) {
    const std::size_t ln = lines.number();
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    split(line, tok);
    if (tok.empty()) continue;
    const std::string_view kw = tok[0];
    if (kw == "v") {
      if (tok.size() < 4 || tok.size() > 5)
        throw MeshError(file, ln, "expected 'v x y z [w]' (3 or 4 numbers), got " + std::to_string(tok.size() - 1) + " values");
      mesh.vertices.emplace_back(number(tok[1], file, ln, "vertex x"), number(tok[2], file, ln, "vertex y"),
                                 number(tok[3], file, ln, "vertex z"));
    } else if (kw == "f") {
      if (tok.size() < 4)
        throw MeshError(file, ln, "expected a face with at least 3 vertex indices, got " + std::to_string(tok.size() - 1));
      face.clear();
      for (std::size_t i = 1; i < tok.size(); ++i) {
        std::string_view t = tok[i];
        const std::size_t slash = t.find('/');
        const std::string_view idx = t.substr(0, slash);
        long long v = 0;
        const auto r = std::from_chars(idx.data(), idx.data() + idx.size(), v);
        if (idx.empty() || r.ec != std::errc() || r.ptr != idx.data() + idx.size() || v == 0)
          throw MeshError(file, ln, "expected a vertex index (a non-zero integer, as in 'f 1 2 3' or 'f 1/1/1 ...'), got " + shown(t));
        const long long n = static_cast<long long>(mesh.vertices.size());
        const long long k = v > 0 ? v - 1 : n + v;
        if (k < 0 || k >= n)
          throw MeshError(file, ln, "vertex index " + std::to_string(v) + " out of range (" + std::to_string(n) +
                                        " vertices defined so far)");
        face.push_back(static_cast<std::uint32_t>(k));
      }
      for (std::size_t i = 1; i + 1 < face.size(); ++i) mesh.triangles.push_back({face[0], face[i], face[i + 1]});
    } else if (kw == "vt" || kw == "vn" || kw == "vp" || kw == "o" || kw == "g" || kw == "s" || kw == "l" ||
               kw == "p" || kw == "mtllib" || kw == "usemtl") {
      continue;
    } else {
      throw MeshError(file, ln, "expected an OBJ statement (v, f, vt, vn, vp, o, g, s, l, p, mtllib, usemtl), got " + shown(kw));
    }
  }
  if (mesh.triangles.empty()) throw MeshError(file, lines.number(), "expected at least one face ('f'), found none");
  return mesh;
}

TriangleMesh parse_ascii_stl(const std::string& text, const std::string& file) {
  struct Tok {
    std::string_view s;
    std::size_t line;
  };
  std::vector<Tok> toks;
  {
    Lines lines(text);
    std::string_view line;
    std::vector<std::string_view> t;
    while (lines.next(line)) {
      split(line, t);
      if (t.empty()) continue;
      // Names after solid/endsolid are free text.
      if (t[0] == "solid" || t[0] == "endsolid") t.resize(1);
      for (auto s : t) toks.push_back({s, lines.number()});
    }
  }
  std::size_t i = 0;
  const std::size_t last_line = toks.empty() ? 1 : toks.back().line;
  auto expect = [&](std::string_view word) {
    if (i >= toks.size()) throw MeshError(file, last_line, "expected '" + std::string(word) + "', got the end of the file");
    if (toks[i].s != word) throw MeshError(file, toks[i].line, "expected '" + std::string(word) + "', got " + shown(toks[i].s));
    ++i;
  };
  auto num = [&](const char* what) {
    if (i >= toks.size()) throw MeshError(file, last_line, std::string("expected a number (") + what + "), got the end of the file");
    const double v = number(toks[i].s, file, toks[i].line, what);
    ++i;
    return v;
  };
  TriangleMesh mesh;
  bool any_solid = false;
  while (i < toks.size()) {
    expect("solid");
    any_solid = true;
    for (;;) {
      if (i >= toks.size()) throw MeshError(file, last_line, "expected 'facet' or 'endsolid', got the end of the file");
      if (toks[i].s == "endsolid") {
        ++i;
        break;
      }
      if (toks[i].s != "facet")
        throw MeshError(file, toks[i].line, "expected 'facet' or 'endsolid', got " + shown(toks[i].s));
      ++i;
      expect("normal");
      num("normal x"), num("normal y"), num("normal z");
      expect("outer");
      expect("loop");
      const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
      for (int k = 0; k < 3; ++k) {
        expect("vertex");
        const double x = num("vertex x"), y = num("vertex y"), z = num("vertex z");
        mesh.vertices.emplace_back(x, y, z);
      }
      expect("endloop");
      expect("endfacet");
      mesh.triangles.push_back({base, base + 1, base + 2});
    }
  }
  if (!any_solid) throw MeshError(file, 1, "expected 'solid', got an empty file");
  if (mesh.triangles.empty()) throw MeshError(file, last_line, "expected at least one 'facet', found none");
  return mesh;
}

float le_float(const unsigned char* p) {
  const std::uint32_t u = static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
                          (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

TriangleMesh parse_binary_stl(const std::string& data, const std::string& file, std::uint32_t count) {
  TriangleMesh mesh;
  mesh.vertices.reserve(std::size_t{count} * 3);
  mesh.triangles.reserve(count);
  const auto* base = reinterpret_cast<const unsigned char*>(data.data());
  for (std::uint32_t t = 0; t < count; ++t) {
    const std::size_t off = 84 + std::size_t{t} * 50;
    const unsigned char* p = base + off + 12;  // skip the normal
    const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d v(le_float(p), le_float(p + 4), le_float(p + 8));
      if (!v.allFinite())
        throw MeshError(file, 0, "triangle " + std::to_string(t) + " (byte offset " + std::to_string(off) +
                                     "): expected finite vertex coordinates");
      mesh.vertices.push_back(v);
      p += 12;
    }
    mesh.triangles.push_back({first, first + 1, first + 2});
  }
  return mesh;
}

bool starts_with_solid(const std::string& data) {
  std::size_t i = 0;
  while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i]))) ++i;
  return data.compare(i, 5, "solid") == 0 && (i + 5 == data.size() || std::isspace(static_cast<unsigned char>(data[i + 5])));
}

/// Binary STL headers may start with "solid" too; text files have no control bytes.
bool has_binary_bytes(const std::string& data) {
  const std::size_t n = std::min<std::size_t>(data.size(), 4096);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(data[i]);
    if (c == 0 || (c < 32 && !std::isspace(c))) return true;
  }
  return false;
}

}  // namespace

TriangleMesh load_obj(const std::string& path) { return parse_obj(read_file(path), path); }

TriangleMesh load_stl(const std::string& path) {
  const std::string data = read_file(path);
  if (data.size() >= 84) {
    const auto* p = reinterpret_cast<const unsigned char*>(data.data()) + 80;
    const std::uint32_t count = static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
                                (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
    const std::size_t needed = 84 + std::size_t{count} * 50;
    if (needed == data.size()) {
      if (count == 0) throw MeshError(path, 0, "binary STL: expected at least one triangle, the header says 0");
      return parse_binary_stl(data, path, count);
    }
    // An ASCII file may start like a binary header; only then is a size mismatch no error.
    if (!starts_with_solid(data) || has_binary_bytes(data))
      throw MeshError(path, 0, "binary STL: the header says " + std::to_string(count) + " triangles (" +
                                   std::to_string(needed) + " bytes) but the file has " + std::to_string(data.size()) +
                                   " bytes (truncated or not an STL file)");
  } else if (!starts_with_solid(data)) {
    throw MeshError(path, 0, "expected an STL file: too short for a binary STL (" + std::to_string(data.size()) +
                                 " of 84 header bytes) and does not start with 'solid'");
  }
  return parse_ascii_stl(data, path);
}

TriangleMesh load_mesh(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : lower(path.substr(dot));
  if (ext == ".obj") return load_obj(path);
  if (ext == ".stl") return load_stl(path);
  throw std::invalid_argument("mesh file " + path + ": expected the extension .obj or .stl");
}

}  // namespace riskplan::mapping
