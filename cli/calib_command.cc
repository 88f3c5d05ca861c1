// vilivo calib show|check|import: the rig file as a person reads it, and its checks.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli/commands.h"
#include "vilivo/core/bev_grid.h"
#include "vilivo/core/error.h"
#include "vilivo/core/rig.h"
#include "vilivo/core/rig_check.h"
#include "vilivo/core/rig_import.h"
#include "vilivo/core/se3.h"
#include "vilivo/core/file_io.h"
#include "vilivo/frontend/ground_homography.h"
#include "vilivo/frontend/body_mask.h"
#include "vilivo/frontend/opencv_fisheye_import.h"
#include <opencv2/imgproc.hpp>
#include "vilivo/frontend/surround_view.h"
#include "vilivo/frontend/surround_view_check.h"
#include "cli/arguments.h"
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

namespace vilivo::cli {

namespace {

constexpr double kDeg = 180.0 / M_PI;

void printRig(const Rig& rig, const std::string& path, const RigCheckReport& report) {
  const VehicleParams& v = rig.vehicle;
  std::printf("rig %s (%s)\n", rig.name.c_str(), path.c_str());
  std::printf("vehicle: wheelbase %.3f m, track %.3f m, length %.3f m, width %.3f m, "
              "rear overhang %.3f m, max steering %.1f deg\n",
              v.wheelbase, v.track, v.length, v.width, v.rear_overhang, v.max_steering_angle_deg);
  std::printf("%-8s %-15s %-10s %6s  %-26s %7s %7s %7s %8s\n", "camera", "model", "resolution",
              "fov", "position in B (m)", "yaw", "pitch", "roll", "ground");
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const RigCamera& c = rig.cameras[i];
    const Eigen::Vector3d& t = c.T_B_C.translation();
    // The optical axis in B: its heading, and its angle below the horizon.
    const Eigen::Vector3d z = c.T_B_C.linear().col(2);
    const double yaw = std::atan2(z.y(), z.x());
    const double pitch_down = std::asin(std::clamp(-z.z(), -1.0, 1.0));
    // Roll: the image x axis against the horizontal to the right of the heading.
    const Eigen::Vector3d x_ref = lookDirection(yaw, pitch_down).col(0);
    const Eigen::Vector3d x = c.T_B_C.linear().col(0);
    const double roll = std::atan2(x_ref.cross(x).dot(z), x_ref.dot(x));
    char res[32];
    std::snprintf(res, sizeof res, "%dx%d", c.model->width(), c.model->height());
    char pos[64];
    std::snprintf(pos, sizeof pos, "(%.3f, %.3f, %.3f)", t.x(), t.y(), t.z());
    std::printf("%-8s %-15s %-10s %6.1f  %-26s %7.1f %7.1f %7.1f %7.1f%%\n", c.name.c_str(),
                c.model->modelName().c_str(), res, c.model->fovDeg(), pos, yaw * kDeg,
                pitch_down * kDeg, std::abs(roll) < 5e-4 ? 0.0 : roll * kDeg, 100.0 * report.coverage_per_camera[i]);
    std::printf("         intrinsics:");
    for (const auto& [k, val] : c.model->params()) std::printf(" %s=%.6g", k.c_str(), val);
    std::printf("\n");
  }
  const BevGrid grid(v.footprintCentre());
  std::printf("surround view: %d x %d px, %.2f m square, %.5f m/px, centred at x = %.3f m in B\n",
              grid.size(), grid.size(), grid.size() * grid.metresPerPixel(),
              grid.metresPerPixel(), grid.centre_B().x());
  std::printf("ground around the car seen by >= 1 camera: %.1f %%, by >= 2 cameras: %.1f %%\n",
              100.0 * report.coverage_one, 100.0 * report.coverage_two);
}


}  // namespace

void addCalibCommands(CLI::App& app, Action* action) {
  CLI::App* calib = app.add_subcommand("calib", "Rig calibration: show, check and import rig files");
  calib->require_subcommand(1);

  auto rig_path = std::make_shared<std::string>();
  CLI::App* show = calib->add_subcommand("show", "Print a rig file as a table");
  show->add_option("RIG", *rig_path, "Rig YAML file (docs/rig-format.md)")->required();
  show->callback([=] {
    *action = [=] {
      const Rig rig = loadCalibration(*rig_path);
      printRig(rig, *rig_path, checkRig(rig));
      return 0;
    };
  });

  CLI::App* check = calib->add_subcommand(
      "check", "Validate a rig file; exits 0 when it can feed a surround view, 1 when it cannot, "
               "2 when the file is malformed");
  auto min_coverage = std::make_shared<double>(95.0);
  check->add_option("RIG", *rig_path, "Rig YAML file")->required();
  check->add_option("--min-coverage", *min_coverage,
                    "Least share of the ground around the car, in percent, that the cameras must see")
      ->check(CLI::Range(0.0, 100.0));
  check->callback([=] {
    *action = [=] {
      const Rig rig = loadCalibration(*rig_path);
      const RigCheckReport report = checkRig(rig, *min_coverage / 100.0);
      for (const std::string& p : report.problems)
        std::cerr << *rig_path << ": " << p << "\n";
      if (!report.ok()) return 1;
      std::printf("%s: ok: %zu cameras, ground around the car seen by >= 1 camera: %.1f %%, "
                  "by >= 2: %.1f %%\n",
                  rig_path->c_str(), rig.cameras.size(), 100.0 * report.coverage_one,
                  100.0 * report.coverage_two);
      return 0;
    };
  });

  struct MeasureArgs {
    std::string rig, output, pictures;
    std::vector<std::string> images;
    double square_m = 0.4;
    double seam_window_m = SurroundViewCheckOptions{}.seam_window_m;
    SurroundViewChoice surround_view;
  };
  auto ma = std::make_shared<MeasureArgs>();
  CLI::App* measure = calib->add_subcommand(
      "measure", "Measure a calibration on images of a checkerboard on the floor: the squares' size in each camera's "
                 "part of the surround view and the offsets at the seams (vilivo/frontend/surround_view_check.h)");
  measure->add_option("IMAGES", ma->images, "One image per camera, in rig order, or CAMERA=FILE each")->required();
  measure->add_option("--rig", ma->rig, "A rig file or a ground-homography calibration")->required();
  measure->add_option("--square-m", ma->square_m, "The checker squares' side in metres (default 0.4)")
      ->check(CLI::Range(0.05, 5.0));
  measure->add_option("--seam-window-m", ma->seam_window_m,
                      "Corners this near a seam (where two cameras' parts of the view touch) measure its offset "
                      "(default 2.0)")
      ->check(CLI::Range(0.1, 20.0));
  addSurroundViewOptions(measure, &ma->surround_view);
  measure->add_option("-o,--output", ma->output, "Also write the measurement as JSON");
  measure->add_option("--pictures", ma->pictures,
                      "Folder for each camera's own bird's-eye view with the corners it found (<camera>.png)");
  measure->callback([=] {
    *action = [=] {
      Rig rig = loadCalibration(ma->rig);
      requireSurroundCameras(rig, ma->rig);
      const std::vector<cv::Mat> images = readRigImages(&rig, ma->images, ma->rig);
      const SurroundView view(rig, surroundViewOptions(ma->surround_view, rig, ma->rig));
      SurroundViewCheckOptions o;
      o.square_m = ma->square_m;
      o.seam_window_m = ma->seam_window_m;
      o.pictures = !ma->pictures.empty();
      if (o.pictures) requireWritableFolder(ma->pictures);
      const SurroundViewCheck r = checkSurroundView(view, images, o);
      for (size_t c = 0; c < r.pictures.size(); ++c) {
        std::vector<uint8_t> png;
        cv::imencode(".png", r.pictures[c], png);
        writeFileAtomic(ma->pictures + "/" + view.cameraName(c) + ".png", std::string(png.begin(), png.end()));
      }
      nlohmann::json j;
      std::printf("%-6s %8s %6s %10s %8s %8s %8s\n", "camera", "corners", "pairs", "square cm", "error", "x cm", "y cm");
      for (const BandSquares& b : r.bands) {
        const double err = b.pairs ? 100.0 * (b.square_m / o.square_m - 1.0) : 0.0;
        std::printf("%-6s %8zu %6zu %10.2f %7.1f%% %8.2f %8.2f\n", b.camera.c_str(), b.corners, b.pairs,
                    100.0 * b.square_m, err, 100.0 * b.square_x_m, 100.0 * b.square_y_m);
        j["bands"].push_back({{"camera", b.camera}, {"corners", b.corners}, {"pairs", b.pairs}, {"square_m", b.square_m},
                              {"square_x_m", b.square_x_m}, {"square_y_m", b.square_y_m}});
      }
      std::printf("%-12s %8s %12s %9s\n", "seam", "matches", "median cm", "max cm");
      for (const SeamOffset& s : r.seams) {
        std::printf("%-12s %8zu %12.1f %9.1f\n", (s.camera_a + "-" + s.camera_b).c_str(), s.matches, 100.0 * s.median_m,
                    100.0 * s.max_m);
        j["seams"].push_back({{"cameras", {s.camera_a, s.camera_b}}, {"matches", s.matches}, {"median_m", s.median_m}, {"max_m", s.max_m}});
      }
      j["square_m"] = o.square_m;
      j["m_per_px"] = view.grid().metresPerPixel();
      if (!ma->output.empty()) writeFileAtomic(ma->output, j.dump(2) + "\n");
      return 0;
    };
  });

  struct MaskArgs {
    std::string rig, output, pictures;
    std::vector<std::string> images;
    double margin_m = 0.3, body_height_m = 1.5;
  };
  auto mk = std::make_shared<MaskArgs>();
  CLI::App* mask = calib->add_subcommand(
      "mask", "Give each camera of a rig a mask of the vehicle's own body (body_mask_px), from the vehicle's box: "
              "rays that meet the ground within the footprint widened by a margin, or meet the box on the way down "
              "(vilivo/frontend/body_mask.h); with images, draws the masks on them to check");
  mask->add_option("IMAGES", mk->images, "Images to draw the masks on (one per camera in rig order, or CAMERA=FILE)");
  mask->add_option("--rig", mk->rig, "A rig file or a ground-homography calibration")->required();
  mask->add_option("--margin-m", mk->margin_m, "The footprint widened by this on every side (default 0.3)")
      ->check(CLI::Range(0.0, 3.0));
  mask->add_option("--body-height-m", mk->body_height_m, "The vehicle box's height (default 1.5)")
      ->check(CLI::Range(0.1, 5.0));
  mask->add_option("--pictures", mk->pictures, "Folder for the images with their masks drawn (<camera>.png)");
  mask->add_option("-o,--output", mk->output, "Rig YAML to write, with the masks")->required();
  mask->callback([=] {
    *action = [=] {
      Rig rig = loadCalibration(mk->rig);
      BodyMaskOptions o;
      o.margin_m = mk->margin_m;
      o.body_height_m = mk->body_height_m;
      for (RigCamera& c : rig.cameras) {
        c.body_mask_px = bodyMaskFromVehicle(c, rig.vehicle, o);
        std::printf("%-6s body mask: %zu points\n", c.name.c_str(), c.body_mask_px.size());
      }
      saveRig(mk->output, rig);
      if (!mk->images.empty()) {
        if (mk->pictures.empty()) throw InputError("", "--pictures", "a folder for the pictures when images are given");
        requireWritableFolder(mk->pictures);
        Rig drawn = rig;
        const std::vector<cv::Mat> images = readRigImages(&drawn, mk->images, mk->rig);
        for (size_t k = 0; k < drawn.cameras.size(); ++k) {
          cv::Mat img = images[k].clone(), shade = images[k].clone();
          std::vector<cv::Point> poly;
          for (const Eigen::Vector2d& p : drawn.cameras[k].body_mask_px) poly.emplace_back(cvRound(p.x()), cvRound(p.y()));
          if (!poly.empty()) {
            cv::fillPoly(shade, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(255, 0, 255));
            cv::addWeighted(img, 0.5, shade, 0.5, 0.0, img);
            cv::polylines(img, std::vector<std::vector<cv::Point>>{poly}, true, cv::Scalar(255, 0, 255), 2);
          }
          std::vector<uint8_t> png;
          cv::imencode(".png", img, png);
          writeFileAtomic(mk->pictures + "/" + drawn.cameras[k].name + ".png", std::string(png.begin(), png.end()));
        }
      }
      std::printf("wrote %s\n", mk->output.c_str());
      return 0;
    };
  });

  struct ImportArgs {
    std::vector<std::string> woodscape;
    std::string kalibr;
    std::vector<std::string> opencv_fisheye;
    std::string layout, homography_out;
    std::string vehicle_from;
    std::string name = "imported";
    std::vector<std::string> names;
    std::vector<double> T_B_I{0, 0, 0, 1, 0, 0, 0};
    double fov_deg = 190.0;
    std::string output;
  };
  auto args = std::make_shared<ImportArgs>();
  CLI::App* import = calib->add_subcommand(
      "import", "Make a rig file from WoodScape per-camera JSON files, a Kalibr camchain, or the OpenCV-fisheye "
                "files and bird's-eye layout of the common surround-view tools (docs/real-data.md)");
  auto* ws = import->add_option("--woodscape", args->woodscape, "WoodScape calibration JSON files");
  auto* kb = import->add_option("--kalibr", args->kalibr, "Kalibr camchain YAML");
  auto* ocv = import->add_option("--opencv-fisheye", args->opencv_fisheye,
                                 "CAMERA=FILE,...: OpenCV FileStorage files (camera_matrix, dist_coeffs, resolution, "
                                 "project_matrix, scale_xy, shift_xy), e.g. front=front.yaml,rear=back.yaml")
                  ->delimiter(',');
  auto* layout = import->add_option("--layout", args->layout,
                                    "With --opencv-fisheye: the bird's-eye layout YAML the project matrices map into");
  import->add_option("--homography-out", args->homography_out,
                     "With --opencv-fisheye: also write the ground-homography calibration (docs/frontend.md)");
  ws->excludes(kb);
  ocv->excludes(ws)->excludes(kb)->needs(layout);
  import->add_option("--vehicle-from", args->vehicle_from,
                     "Rig file whose vehicle block the new rig takes (with --opencv-fisheye, the layout's own vehicle "
                     "block serves)");
  import->add_option("--name", args->name, "Name of the new rig");
  import->add_option("--names", args->names, "Kalibr: camera names in camchain order")
      ->delimiter(',');
  import->add_option("--T-B-I", args->T_B_I,
                     "Kalibr: the IMU in B as qx qy qz qw tx ty tz (default identity)")
      ->expected(7);
  import->add_option("--fov-deg", args->fov_deg, "Field of view of the lenses");
  import->add_option("-o,--output", args->output, "Rig YAML to write")->required();
  import->callback([=] {
    *action = [=] {
      if (args->woodscape.empty() && args->kalibr.empty() && args->opencv_fisheye.empty())
        throw InputError("", "--woodscape, --kalibr or --opencv-fisheye", "one calibration source", "none");
      Rig rig;
      rig.name = args->name;
      if (!args->vehicle_from.empty()) rig.vehicle = loadRig(args->vehicle_from).vehicle;
      else if (args->opencv_fisheye.empty())
        throw InputError("", "--vehicle-from", "a rig file whose vehicle block the new rig takes", "none");
      if (!args->opencv_fisheye.empty()) {
        std::vector<std::pair<std::string, std::string>> files;
        for (const std::string& f : args->opencv_fisheye) {
          const size_t eq = f.find('=');
          if (eq == std::string::npos || eq == 0 || eq + 1 == f.size())
            throw InputError("", "--opencv-fisheye", "CAMERA=FILE pairs", "'" + f + "'");
          files.emplace_back(f.substr(0, eq), f.substr(eq + 1));
        }
        const BirdsEyeLayout layout = parseBirdsEyeLayout(readFile(args->layout), args->layout);
        if (args->vehicle_from.empty()) {
          if (!layout.vehicle)
            throw InputError(args->layout, "vehicle", "the car's dimensions (a rig file's vehicle block), or --vehicle-from");
          rig.vehicle = *layout.vehicle;
        }
        const GroundHomographyCalibration calib =
            importOpenCvFisheyeSurround(files, layout, args->layout, rig.vehicle, args->fov_deg, args->name);
        std::vector<GroundPoseFit> fits;
        rig = rigFromGroundHomographies(calib, args->layout, &fits);
        rig.name = args->name;
        for (size_t i = 0; i < fits.size(); ++i) {
          const GroundPoseFit& f = fits[i];
          const Eigen::Vector3d t = f.T_B_C.translation();
          std::printf("%-6s fov %.1f deg, at (%.3f, %.3f, %.3f) m; homography columns ratio %.4f cosine %.4f; "
                      "nearest pose explains it to %.1f cm RMS on the ground (max %.1f cm, %zu points), %.2f px\n",
                      calib.cameras[i].name.c_str(), calib.cameras[i].model->fovDeg(), t.x(), t.y(), t.z(),
                      f.norm_ratio, f.cosine, 100 * f.ground_rms_m, 100 * f.ground_max_m, f.points, f.image_rms_px);
        }
        if (!args->homography_out.empty()) {
          writeFileAtomic(args->homography_out, formatGroundHomographyCalibration(calib));
          std::printf("wrote %s\n", args->homography_out.c_str());
        }
      } else if (!args->woodscape.empty()) {
        for (const auto& f : args->woodscape) rig.cameras.push_back(importWoodScapeCamera(f, args->fov_deg));
      } else {
        const auto& q = args->T_B_I;
        const Eigen::Isometry3d T_B_I =
            makeIsometry(Eigen::Quaterniond(q[3], q[0], q[1], q[2]), {q[4], q[5], q[6]});
        rig.cameras = importKalibrCamchain(args->kalibr, T_B_I, args->fov_deg, args->names);
      }
      saveRig(args->output, rig);
      // Read back what was written: the same checks as any rig file.
      const Rig back = loadRig(args->output);
      std::printf("wrote %s: %zu cameras\n", args->output.c_str(), back.cameras.size());
      return 0;
    };
  });
}

}  // namespace vilivo::cli
