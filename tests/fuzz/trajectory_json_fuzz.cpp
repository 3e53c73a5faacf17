// libFuzzer target: any bytes given to the trajectory JSON reader (Trajectory::from_json) either
// give a trajectory or raise ArtifactError. Anything else (a crash, another exception, a sanitizer
// report, a hang, an allocation beyond the rss limit) is a bug. A trajectory that is read must
// validate, write again (to_json) and read back to the same text.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "riskplan/mapping/errors.hpp"
#include "riskplan/motion/trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using riskplan::mapping::ArtifactError;
  using riskplan::motion::Trajectory;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Trajectory tr;
  try {
    tr = Trajectory::from_json(text, "fuzz-trajectory.json");
  } catch (const ArtifactError&) {
    return 0;
  }
  try {
    tr.validate();
    const std::string written = tr.to_json();
    if (Trajectory::from_json(written, "written-trajectory.json").to_json() != written) std::abort();
  } catch (const std::invalid_argument&) {
    std::abort();  // what the reader accepted must validate, and what the writer wrote be readable
  }
  return 0;
}
