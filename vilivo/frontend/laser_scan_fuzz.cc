// libFuzzer target for a CSM JSON scan (fromCsmJson, what `vilivo scan-match` reads): a scan or an
// InputError naming the file, never another exception, a crash or a sanitizer report; a scan it
// accepts has as many ranges as angles and finite values where it says they are valid. Built and
// run by scripts/fuzz.sh, seeded with scans the virtual LiDAR writes.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "vilivo/core/error.h"
#include "vilivo/frontend/laser_scan.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const vilivo::LaserScan scan = vilivo::fromCsmJson(text, "fuzz.json");
    if (scan.range.size() != scan.theta.size() || scan.valid.size() != scan.range.size()) std::abort();
    for (size_t i = 0; i < scan.range.size(); ++i)
      if (scan.valid[i] && (!std::isfinite(scan.range[i]) || !std::isfinite(scan.theta[i]))) std::abort();
  } catch (const vilivo::InputError&) {
  }
  return 0;
}
