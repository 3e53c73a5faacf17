// OBJ and STL (ASCII and binary) loading, placement, ray hits on meshes and file:line errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "helpers.hpp"
#include "riskplan/mapping/errors.hpp"
#include "riskplan/mapping/mesh.hpp"
#include "riskplan/mapping/scene.hpp"

namespace riskplan::mapping {
namespace {

using Eigen::Vector3d;
using testing::TempDir;
using testing::write_text;
constexpr double kPi = 3.14159265358979323846;

// A unit cube [0,1]^3 as quads, exercising v/vt/vn index forms, comments and negative indices.
const char* kCubeObj = R"(# cube
mtllib cube.mtl
o cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
vt 0 0
vn 0 0 1
usemtl grey
s off
f 1 4 3 2
f 5 6 7 8
f 1/1 2/1 6/1 5/1
f 2//1 3//1 7//1 6//1
f 3/1/1 4/1/1 8/1/1 7/1/1
f -8 -4 -1 -5
)";

/// The 12 triangles of the unit cube as (a, b, c) corner triples.
std::vector<std::array<Vector3d, 3>> cube_triangles() {
  const Vector3d c[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {0, 4, 7, 3}};
  std::vector<std::array<Vector3d, 3>> t;
  for (const auto& q : quads) {
    t.push_back({c[q[0]], c[q[1]], c[q[2]]});
    t.push_back({c[q[0]], c[q[2]], c[q[3]]});
  }
  return t;
}

std::string ascii_stl() {
  std::string s = "solid cube exported by a test\n";
  for (const auto& t : cube_triangles()) {
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (const auto& v : t) s += "      vertex " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid cube\n";
}

std::string binary_stl() {
  std::string s(80, ' ');
  std::memcpy(&s[0], "solid but binary", 16);  // binary files may start with "solid" too
  const auto tris = cube_triangles();
  const std::uint32_t n = static_cast<std::uint32_t>(tris.size());
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tris) {
    float f[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) f[3 + 3 * k + j] = static_cast<float>(t[static_cast<std::size_t>(k)][j]);
    s.append(reinterpret_cast<const char*>(f), sizeof f);
    s.append(2, '\0');
  }
  return s;
}

/// Cube hits: from x = -5 along +x at (y, z) inside the face the range is 5 (then scaled/posed).
void expect_unit_cube(const Scene& s) {
  RayHit h = s.raycast({-5, 0.3, 0.6}, {1, 0, 0}, 100);
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.distance, 5.0, 1e-9);
  EXPECT_NEAR((h.normal - Vector3d(-1, 0, 0)).norm(), 0.0, 1e-12);
  h = s.raycast({0.5, 0.5, 9}, {0, 0, -1}, 100);
  EXPECT_NEAR(h.distance, 8.0, 1e-9);
  // From inside the closed mesh: out through the far face.
  EXPECT_NEAR(s.raycast({0.5, 0.5, 0.5}, {0, 1, 0}, 100).distance, 0.5, 1e-9);
  // Along a diagonal that crosses the shared edge of two triangles (no crack).
  EXPECT_NEAR(s.raycast({0.5, 0.5, -3}, {0, 0, 1}, 100).distance, 3.0, 1e-9);
  EXPECT_FALSE(s.raycast({-5, 1.2, 0.5}, {1, 0, 0}, 100).hit());
  EXPECT_NEAR(s.distance(Vector3d(3, 0.5, 0.5)), 2.0, 1e-9);
  EXPECT_NEAR(s.distance(Vector3d(0.5, 0.5, 0.6)), 0.4, 1e-9);
}

TEST(MeshObj, LoadsQuadsWithAllIndexForms) {
  TempDir dir;
  const auto path = dir.file("cube.obj");
  write_text(path, kCubeObj);
  const TriangleMesh m = load_obj(path);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  Scene s;
  s.add_mesh(path, {}, 1.0, "cube");
  EXPECT_EQ(s.num_triangles(), 12u);
  expect_unit_cube(s);
}

TEST(MeshObj, PoseAndScale) {
  TempDir dir;
  const auto path = dir.file("cube.obj");
  write_text(path, kCubeObj);
  Scene s;
  // Scaled to 2 m, yawed 90 degrees (x -> y, y -> -x), moved to (10, 0, -1).
  s.add_mesh(path, MeshPose{10, 0, -1, kPi / 2}, 2.0);
  const Aabb b = s.bounds();
  EXPECT_NEAR((b.min - Vector3d(8, 0, -1)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((b.max - Vector3d(10, 2, 1)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.raycast({0, 1, 0}, {1, 0, 0}, 100).distance, 8.0, 1e-9);
  EXPECT_NEAR(s.raycast({9, 1, 5}, {0, 0, -1}, 100).distance, 4.0, 1e-9);
}

TEST(MeshStl, AsciiAndBinaryGiveTheSameCube) {
  TempDir dir;
  write_text(dir.file("a.stl"), ascii_stl());
  write_text(dir.file("b.STL"), binary_stl());
  const TriangleMesh a = load_stl(dir.file("a.stl"));
  const TriangleMesh b = load_mesh(dir.file("b.STL"));
  ASSERT_EQ(a.triangles.size(), 12u);
  ASSERT_EQ(b.triangles.size(), 12u);
  for (std::size_t i = 0; i < a.vertices.size(); ++i) EXPECT_NEAR((a.vertices[i] - b.vertices[i]).norm(), 0.0, 1e-6);
  Scene sa, sb;
  sa.add_mesh(dir.file("a.stl"));
  sb.add_mesh(dir.file("b.STL"));
  expect_unit_cube(sa);
  expect_unit_cube(sb);
}

/// Expects load_mesh(path) to throw MeshError at `line` with `needle` in the message.
void expect_mesh_error(const std::string& path, std::size_t line, const std::string& needle) {
  try {
    load_mesh(path);
    FAIL() << "no error for " << path;
  } catch (const MeshError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    if (line > 0) EXPECT_EQ(std::string(e.what()).rfind(path + ":" + std::to_string(line) + ": ", 0), 0u) << e.what();
  }
}

TEST(MeshErrors, ObjNamesFileLineAndExpectation) {
  TempDir dir;
  auto obj = [&](const std::string& name, const std::string& text) {
    write_text(dir.file(name), text);
    return dir.file(name);
  };
  expect_mesh_error(obj("short.obj", "v 0 0 0\nv 1 0 0\nv 1 1\nf 1 2 3\n"), 3, "expected 'v x y z [w]'");
  expect_mesh_error(obj("num.obj", "v 0 0 0\nv 1 zero 0\n"), 2, "expected a number (vertex y), got 'zero'");
  expect_mesh_error(obj("range.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\n\nf 1 2 4\n"), 5, "vertex index 4 out of range (3 vertices");
  expect_mesh_error(obj("zero.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 0 1 2\n"), 4, "expected a vertex index");
  expect_mesh_error(obj("two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n"), 3, "at least 3 vertex indices");
  expect_mesh_error(obj("kw.obj", "v 0 0 0\nbogus 1 2 3\n"), 2, "expected an OBJ statement");
  expect_mesh_error(obj("inf.obj", "v 0 0 inf\n"), 1, "finite");
  expect_mesh_error(obj("empty.obj", "# nothing\nv 0 0 0\n"), 2, "expected at least one face");
  expect_mesh_error(dir.file("missing.obj"), 0, "cannot open");
  EXPECT_THROW(load_mesh(dir.file("cube.ply")), std::invalid_argument);
}

TEST(MeshErrors, StlNamesLineOrByteOffset) {
  TempDir dir;
  std::string bad = ascii_stl();
  bad.replace(bad.find("endloop"), 7, "endlop");  // line 7 of the first facet
  write_text(dir.file("bad.stl"), bad);
  expect_mesh_error(dir.file("bad.stl"), 7, "expected 'endloop', got 'endlop'");
  std::string num = ascii_stl();
  num.replace(num.find("vertex ") + 7, 1, "x");
  write_text(dir.file("num.stl"), num);
  expect_mesh_error(dir.file("num.stl"), 4, "expected a number (vertex x)");
  write_text(dir.file("cut.stl"), ascii_stl().substr(0, 200));
  try {
    load_stl(dir.file("cut.stl"));
    FAIL() << "no error for a cut ASCII STL";
  } catch (const MeshError& e) {
    EXPECT_GT(e.line(), 0u);
    EXPECT_NE(std::string(e.what()).find("end of the file"), std::string::npos) << e.what();
  }
  write_text(dir.file("trunc.stl"), binary_stl().substr(0, 84 + 50 * 5 + 7));
  expect_mesh_error(dir.file("trunc.stl"), 0, "the header says 12 triangles (684 bytes) but the file has 341 bytes");
  write_text(dir.file("tiny.stl"), "abc");
  expect_mesh_error(dir.file("tiny.stl"), 0, "does not start with 'solid'");
  write_text(dir.file("nofacet.stl"), "solid x\nendsolid x\n");
  expect_mesh_error(dir.file("nofacet.stl"), 2, "expected at least one 'facet'");
}

TEST(MeshBvh, TessellatedSphereMatchesTheAnalyticSphere) {
  // A UV sphere of radius 3 with 2 * 160 * 80 triangles; its facets lie within r (1 - cos(pi/80))
  // of the true sphere, so ray ranges agree to about 2 mm.
  TriangleMesh m;
  const int nu = 160, nv = 80;
  const double r = 3.0;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double th = kPi * j / nv, ph = 2 * kPi * i / nu;
      m.vertices.emplace_back(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th));
    }
  auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * nu + (i % nu)); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  Scene mesh, ball;
  mesh.add_mesh(std::move(m), MeshPose{5, -2, 1, 0.3});
  ball.add_sphere({5, -2, 1}, r);
  const double tol = r * (1 - std::cos(kPi / nv)) * 2 + 1e-9;
  std::size_t hits = 0;
  for (int k = 0; k < 4000; ++k) {
    const double a = 0.0137 * k, b = 0.0071 * k;
    const Vector3d o = Vector3d(5, -2, 1) + 10 * Vector3d(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b));
    const Vector3d d = (Vector3d(5 + std::sin(3.1 * k), -2 + std::cos(1.7 * k), 1 + std::sin(0.9 * k)) - o).normalized();
    const RayHit hm = mesh.raycast(o, d, 100), hb = ball.raycast(o, d, 100);
    if (hb.hit() && hm.hit()) {
      ++hits;
      EXPECT_NEAR(hm.distance, hb.distance, std::max(tol, 0.1 * (1 - std::abs(hb.normal.dot(d))))) << k;
    } else if (hb.hit() != hm.hit()) {
      // Only rays grazing the silhouette may disagree.
      const RayHit& h = hb.hit() ? hb : hm;
      EXPECT_LT(std::abs(h.normal.dot(d)), 0.2) << k;
    }
    // Inside the mesh, the ray leaves through it.
    const RayHit in = mesh.raycast(Vector3d(5, -2, 1), d, 100);
    ASSERT_TRUE(in.hit());
    EXPECT_NEAR(in.distance, r, tol);
  }
  EXPECT_GT(hits, 2000u);
  EXPECT_NEAR(mesh.distance(Vector3d(5, -2, 1 + 2 * r)), r, tol);
}

}  // namespace
}  // namespace riskplan::mapping
