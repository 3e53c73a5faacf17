// libFuzzer target: any bytes given to the roadmap.json reader (Roadmap::from_json) either give a
// roadmap or raise ArtifactError. Anything else (a crash, another exception, a sanitizer report, a
// hang, an allocation beyond the rss limit) is a bug. A roadmap that is read must write again
// (to_json) and read back to the same text.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "riskplan/mapping/errors.hpp"
#include "riskplan/mapping/roadmap.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace riskplan::mapping;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Roadmap roadmap;
  try {
    roadmap = Roadmap::from_json(text, "fuzz-roadmap.json");
  } catch (const ArtifactError&) {
    return 0;
  }
  try {
    const std::string written = roadmap.to_json();
    if (Roadmap::from_json(written, "written-roadmap.json").to_json() != written) std::abort();
  } catch (const std::invalid_argument&) {
    std::abort();  // what the reader accepted must be consistent, and what the writer wrote readable
  }
  return 0;
}
