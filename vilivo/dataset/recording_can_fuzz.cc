// libFuzzer target for a recording's CAN CSV (parseRecordingCan, what `vilivo dataset import`
// reads): any text either gives messages within the dataset's physical limits, in increasing time,
// or an InputError naming the file; another exception, a crash or a sanitizer report is a finding.
// Built and run by scripts/fuzz.sh, seeded with the corpus's CAN logs.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "vilivo/core/error.h"
#include "vilivo/dataset/dataset_files.h"
#include "vilivo/dataset/recording_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    bool from_yaw = false;
    const std::vector<vilivo::CanSample> can = vilivo::parseRecordingCan(text, "can.csv", 2.7, &from_yaw);
    for (size_t i = 0; i < can.size(); ++i) {
      if (!(std::abs(can[i].wheel_speed) <= vilivo::kMaxWheelSpeed)) std::abort();
      if (!(std::abs(can[i].steering_angle) <= vilivo::kMaxSteeringAngle)) std::abort();
      if (i > 0 && !(can[i].timestamp > can[i - 1].timestamp)) std::abort();
    }
  } catch (const vilivo::InputError&) {
  }
  return 0;
}
