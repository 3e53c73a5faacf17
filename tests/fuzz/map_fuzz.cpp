// libFuzzer target: any bytes given to the occupancy map reader (OccupancyMap::load, as `.bt` and
// as `.ot`) either give a map or raise MapFileError. Anything else (a crash, another exception, a
// sanitizer report, a hang, an allocation beyond the rss limit) is a bug. A map that is read must
// save again, and saving what that save loads back must give the same bytes (the file format is a
// fixed point after one round), in both formats.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "fuzz_util.hpp"
#include "riskplan/mapping/errors.hpp"
#include "riskplan/mapping/occupancy_map.hpp"

namespace {

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using riskplan::fuzz::ScratchFile;
  using riskplan::mapping::MapFileError;
  using riskplan::mapping::OccupancyMap;
  static const ScratchFile in_bt("in.bt"), in_ot("in.ot"), out_bt("out.bt"), out_ot("out.ot");
  const char* bytes = reinterpret_cast<const char*>(data);
  for (const auto& [in, out] : {std::pair{&in_bt, &out_bt}, std::pair{&in_ot, &out_ot}}) {
    OccupancyMap map;
    try {
      map = OccupancyMap::load(in->write(bytes, size));
    } catch (const MapFileError&) {
      continue;
    }
    if (!(map.resolution() > 0.0)) std::abort();
    try {
      map.save(out->path());
      const std::string first = bytes_of(out->path());
      OccupancyMap::load(out->path()).save(out->path());
      if (bytes_of(out->path()) != first) std::abort();
    } catch (const MapFileError&) {
      std::abort();  // a map that was read must save and read back
    }
  }
  return 0;
}
