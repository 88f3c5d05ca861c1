// libFuzzer target for the calibration files of a surround-view workshop a user hands over: the
// bird's-eye layout YAML (parseBirdsEyeLayout), a camera's OpenCV FileStorage YAML
// (parseOpenCvFisheyeCalibration, OpenCV's own parser underneath) and the project's
// ground-homography file (parseGroundHomographyCalibration). The first input byte picks the parser
// (modulo 3), the rest is the file. Each must answer with a result or an InputError naming the
// file; any other exception, a crash or a sanitizer report is a finding. Built and run by
// scripts/fuzz.sh, seeded with the corpus's files.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "vilivo/core/error.h"
#include "vilivo/frontend/ground_homography.h"
#include "vilivo/frontend/opencv_fisheye_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 3) {
      case 0: {
        const vilivo::BirdsEyeLayout l = vilivo::parseBirdsEyeLayout(text, "layout.yaml");
        if (!(l.m_per_px > 0) || l.car_left >= l.car_right) std::abort();
        for (const auto& c : l.cameras) (void)vilivo::layoutFromProjected(c);
        break;
      }
      case 1: {
        const vilivo::OpenCvFisheyeCalibration c = vilivo::parseOpenCvFisheyeCalibration(text, "front.yaml");
        if (!(c.K(0, 0) > 0) || c.width < 2) std::abort();
        break;
      }
      default: {
        const vilivo::GroundHomographyCalibration c = vilivo::parseGroundHomographyCalibration(text, "calib.yaml");
        for (const auto& cam : c.cameras)
          if (!cam.model) std::abort();
        break;
      }
    }
  } catch (const vilivo::InputError&) {
  }
  return 0;
}
