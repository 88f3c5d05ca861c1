// libFuzzer target for a scenario YAML (parseScenario, what `vilivo sim`, `scenario show` and
// `experiment` read first), resolved against scenes/scenarios/ so that the committed rigs load
// (run it from the repository root, as scripts/fuzz.sh does). A scenario or an InputError naming
// the file; another exception, a crash or a sanitizer report is a finding, and so is a parsed
// scenario outside the limits the parser promises (rates, frames). Seeded with the committed
// scenarios.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "sim/trajectory/scenario.h"
#include "vilivo/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const vilivo::sim::Scenario s = vilivo::sim::parseScenario(text, "fuzz.yaml", "scenes/scenarios");
    if (!(s.camera_hz >= 0.1 && s.camera_hz <= 1000) || !(s.can_hz >= 0.1 && s.can_hz <= 1000)) std::abort();
    if (s.rig.cameras.empty()) std::abort();
  } catch (const vilivo::InputError&) {
  }
  return 0;
}
