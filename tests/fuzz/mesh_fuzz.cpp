// libFuzzer target: any bytes given to the mesh readers (load_obj, load_stl through load_mesh)
// either give a mesh or raise MeshError. Anything else (a crash, another exception, a sanitizer
// report, a hang, an allocation beyond the rss limit) is a bug. Every input goes to both readers,
// so the shipped OBJ and STL seeds serve both. A mesh that is read must be well formed: at least
// one triangle, every index in range, every coordinate finite.

#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_util.hpp"
#include "riskplan/mapping/errors.hpp"
#include "riskplan/mapping/mesh.hpp"

namespace {

void check(const riskplan::mapping::TriangleMesh& mesh) {
  if (mesh.triangles.empty()) std::abort();
  for (const auto& v : mesh.vertices)
    if (!v.allFinite()) std::abort();
  for (const auto& t : mesh.triangles)
    for (const std::uint32_t i : t)
      if (i >= mesh.vertices.size()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace riskplan::mapping;
  static const riskplan::fuzz::ScratchFile obj("mesh.obj"), stl("mesh.stl");
  const char* bytes = reinterpret_cast<const char*>(data);
  for (const auto* file : {&obj, &stl}) {
    try {
      check(load_mesh(file->write(bytes, size)));
    } catch (const MeshError&) {
    }
  }
  return 0;
}
