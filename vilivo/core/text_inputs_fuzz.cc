// libFuzzer target for the text files of vilivo/core a user hands over: a rig YAML (parseRig) and a
// TUM trajectory (parseTum). The first input byte picks the parser (bit 0), the rest is the file.
// Either parser must answer with a result or an InputError naming the file; any other exception,
// a crash or a sanitizer report is a finding, and so is a parsed rig with a camera without a model.
// Built and run by scripts/fuzz.sh, seeded with the committed rigs and trajectories.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "vilivo/core/error.h"
#include "vilivo/core/rig.h"
#include "vilivo/core/tum.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] & 1) {
      std::istringstream in(text);
      const vilivo::Trajectory t = vilivo::parseTum(in, "fuzz.tum");
      (void)t;
    } else {
      const vilivo::Rig rig = vilivo::parseRig(text, "fuzz.yaml");
      for (const vilivo::RigCamera& c : rig.cameras) {
        if (!c.model) std::abort();
      }
    }
  } catch (const vilivo::InputError&) {
  }
  return 0;
}
