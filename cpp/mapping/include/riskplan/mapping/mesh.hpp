#pragma once
/// @file
/// Triangle meshes and their readers: Wavefront OBJ (`v` and `f` statements; polygons are
/// fan-triangulated) and STL (ASCII and binary, told apart by the binary size rule).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace riskplan::mapping {

/// An indexed triangle mesh in metres.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< indices into `vertices`
};

/// Reads an OBJ file. Recognised statements: `v x y z [w]`, `f i j k ...` with indices of the
/// forms `i`, `i/t`, `i//n`, `i/t/n` (1-based; negative counts back from the last vertex);
/// `vt vn vp o g s l mtllib usemtl` and comments are skipped. Anything else, a malformed
/// number, a non-finite coordinate, an index out of range, a face with fewer than three vertices
/// or a file without faces throws MeshError naming the file, the line and what was expected.
TriangleMesh load_obj(const std::string& path);

/// Reads an STL file, binary (84-byte header + count, 50 bytes per triangle; chosen when the file
/// size matches the count) or ASCII (`solid` ... `facet normal`/`outer loop`/3 `vertex`/`endloop`/
/// `endfacet` ... `endsolid`). Errors throw MeshError with the line (ASCII) or the byte offset
/// in the reason (binary, line 0).
TriangleMesh load_stl(const std::string& path);

/// load_obj or load_stl by the file extension (.obj or .stl, any case); other extensions throw
/// std::invalid_argument.
TriangleMesh load_mesh(const std::string& path);

}  // namespace riskplan::mapping
