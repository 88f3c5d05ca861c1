// vilivo frontend DATASET --frame N -o DIR: the front end's stages on one frame, as pictures
// (surround view, mask overlay, scan points, features) and numbers, for docs and the dashboard;
// vilivo surround-view --rig RIG IMAGE...: the same for any images of the rig's cameras.
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <optional>
#include <filesystem>
#include <vector>

#include "cli/arguments.h"
#include "cli/commands.h"
#include "eval/experiment/scenario_noise.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/se3.h"
#include "vilivo/dataset/dataset_reader.h"
#include "vilivo/frontend/free_space_segmenter.h"
#include "vilivo/frontend/ground_features.h"
#include "vilivo/frontend/ground_homography.h"
#include "vilivo/frontend/inspection.h"
#include "vilivo/frontend/noisy_segmenter.h"
#include "vilivo/frontend/segmenters.h"
#include "vilivo/frontend/surround_view.h"
#include "vilivo/frontend/virtual_lidar.h"

namespace vilivo::cli {

namespace {

namespace fs = std::filesystem;

void writePng(const std::string& path, const cv::Mat& img) {
  std::vector<uint8_t> buf;
  if (!cv::imencode(".png", img, buf)) throw InputError(path, "", "a PNG that can be encoded");
  writeFileAtomic(path, std::string(buf.begin(), buf.end()));
}

struct FrontendArgs {
  std::string dataset, output, calibration, segmenter, model;
  size_t frame = 0;
  uint64_t seed = 0;
  bool seed_given = false;
  bool no_verify = false;
  SurroundViewChoice surround_view;
};

// One frame's images through the front end, written to `out` as pictures and numbers. `labels`
// may be empty (the onnx segmenter needs none); `exact` (the simulator's free space) and
// `true_pose` (x, y, yaw) may be absent.
struct FrameInput {
  std::string source;  // what the frame came from, for the report
  size_t frame = 0;
  double timestamp = 0.0;
  std::vector<cv::Mat> rgb, labels;
  cv::Mat exact;
  std::optional<Eigen::Vector3d> true_pose;
};

int inspectFrame(const Rig& rig, const SurroundViewOptions& svo, const FrameInput& f, const SegmenterOptions& so,
                 const std::string& output) {
  const SurroundView view(rig, svo);
  SegmentationInput in;
  in.frame = f.frame;
  in.surround_view = view.render(f.rgb);
  in.labels = f.labels;
  const fs::path out(output);
  writePng((out / "surround_view.png").string(), in.surround_view);
  if (so.name == "none") {
    std::printf("wrote %s/surround_view.png\n", output.c_str());
    return 0;
  }
  const std::unique_ptr<FreeSpaceSegmenter> made = makeSegmenter(so, view);
  const FreeSpaceSegmenter& segmenter = *made;
  const cv::Mat mask = segmenter.segment(in);

  const VirtualLidar lidar(view.grid());
  const VirtualLidar::Result vl = lidar.process(mask, f.timestamp);
  LaserScan scan = vl.scan;
  const GroundFeatures features = GroundFeatureExtractor(view.grid()).extract(in.surround_view, mask);

  nlohmann::json report;
  report["source"] = f.source;
  report["frame"] = f.frame;
  report["timestamp"] = f.timestamp;
  report["segmenter"] = segmenter.name();
  report["scan_valid_rays"] = scan.validCount();
  report["contour_points"] = vl.contour_px.size();
  report["features"] = features.features.size();
  LaserScan exact_scan;
  if (!f.exact.empty()) {
    exact_scan = lidar.scan(f.exact, scan.timestamp);
    const ScanComparison c = compareScans(scan, exact_scan);
    report["iou"] = freeSpaceIoU(mask, f.exact);
    report["exact_scan_valid_rays"] = exact_scan.validCount();
    report["range_error"] = {{"both_valid", c.both_valid},
                             {"only_scan", c.only_scan},
                             {"only_exact", c.only_reference},
                             {"median_m", c.median_abs_error},
                             {"mean_m", c.mean_abs_error},
                             {"p90_m", c.p90_abs_error}};
  }
  if (f.true_pose) scan.true_pose = *f.true_pose;

  writePng((out / "mask.png").string(), mask);
  writePng((out / "mask_overlay.png").string(), drawMaskOverlay(in.surround_view, mask, f.exact));
  writePng((out / "scan.png").string(), drawScan(view.grid(), mask, scan, f.exact.empty() ? nullptr : &exact_scan));
  writePng((out / "features.png").string(), drawFeatures(in.surround_view, features));
  writeFileAtomic((out / "scan.json").string(), toCsmJson(scan) + "\n");
  writeFileAtomic((out / "frontend.json").string(), report.dump(2) + "\n");

  std::printf("%s frame %zu (%s segmenter): %zu scan rays, %zu features", f.source.c_str(), f.frame,
              segmenter.name().c_str(), scan.validCount(), features.features.size());
  if (!f.exact.empty())
    std::printf(", IoU %.3f, range error median %.3f m (p90 %.3f m) vs the exact scan", report["iou"].get<double>(),
                report["range_error"]["median_m"].get<double>(), report["range_error"]["p90_m"].get<double>());
  std::printf("\nwrote %s/{surround_view,mask,mask_overlay,scan,features}.png, scan.json, frontend.json\n",
              output.c_str());
  return 0;
}

int runFrontend(const FrontendArgs& a) {
  // An inspection tool: a dataset still being written (no manifest yet) is fine.
  const DatasetReader dataset(a.dataset, /*allow_incomplete=*/true, /*verify=*/!a.no_verify);
  const std::string rig_path =
      a.calibration.empty() ? (fs::path(a.dataset) / "calibration" / "rig.yaml").string()
                            : a.calibration;
  const Rig rig = a.calibration.empty() ? dataset.rig() : loadSurroundCalibration(a.calibration);
  requireSurroundCameras(rig, rig_path);
  if (a.frame >= dataset.frameCount())
    throw InputError(a.dataset, "--frame",
                     "a frame below " + std::to_string(dataset.frameCount()), std::to_string(a.frame));

  FrameInput f;
  f.source = a.dataset;
  f.frame = a.frame;
  f.timestamp = dataset.timestamp(a.frame);
  bool have_labels = true;
  for (const RigCamera& c : rig.cameras) {
    const cv::Mat img = dataset.rgb(c.name, a.frame);  // names the file when missing or corrupt
    if (img.cols != c.model->width() || img.rows != c.model->height())
      throw InputError(dataset.rgbPath(c.name, a.frame), "camera " + c.name,
                       std::to_string(c.model->width()) + "x" + std::to_string(c.model->height()) +
                           " pixels (the calibration's resolution)",
                       std::to_string(img.cols) + "x" + std::to_string(img.rows));
    f.rgb.push_back(img);
    const cv::Mat l = have_labels ? dataset.label(c.name, a.frame) : cv::Mat();
    if (l.empty()) {
      have_labels = false;
      continue;
    }
    if (l.size() != img.size())
      throw InputError(a.dataset, "camera " + c.name, "label images of the camera's size");
    f.labels.push_back(l);
  }
  const std::string segmenter = segmenterForDataset(a.segmenter, have_labels, "ground-truth", a.dataset);
  if (!have_labels) f.labels.clear();
  f.exact = dataset.freeSpace(a.frame);
  const Trajectory& gt = dataset.groundTruth();
  if (a.frame < gt.size()) {
    const Eigen::Isometry3d& T = gt[a.frame].T_W_B;
    f.true_pose = Eigen::Vector3d(T.translation().x(), T.translation().y(), yawOf(T.linear()));
  }
  SegmenterOptions so;
  so.name = segmenter;
  so.noise = eval::datasetNoise(a.dataset, SegmentationNoiseParams{});
  if (a.seed_given) so.noise.seed = a.seed;
  so.onnx_model = a.model;
  return inspectFrame(rig, surroundViewOptions(a.surround_view, rig, rig_path), f, so, a.output);
}

struct SurroundViewArgs {
  std::string rig, output, segmenter = "onnx", model;
  std::vector<std::string> images;
  SurroundViewChoice surround_view;
};

int runSurroundView(const SurroundViewArgs& a) {
  Rig rig = loadSurroundCalibration(a.rig);
  FrameInput f;
  f.source = a.rig;
  f.rgb = readRigImages(&rig, a.images, a.rig);
  SegmenterOptions so;
  so.name = a.segmenter;
  so.onnx_model = a.model;
  return inspectFrame(rig, surroundViewOptions(a.surround_view, rig, a.rig), f, so, a.output);
}

}  // namespace

void addFrontendCommands(CLI::App& app, Action* action) {
  auto a = std::make_shared<FrontendArgs>();
  CLI::App* fe = app.add_subcommand(
      "frontend", "The front end on one frame of a dataset: surround view, free-space mask, "
                  "virtual LiDAR scan and ORB features as PNGs, the scan as CSM JSON");
  fe->add_option("DATASET", a->dataset, "Dataset folder (docs/dataset-format.md)")->required();
  fe->add_option("--frame", a->frame, "Frame index")->required();
  fe->add_option("-o,--output", a->output, "Output folder")->required();
  addNoVerifyOption(fe, &a->no_verify);
  fe->add_option("--segmenter", a->segmenter,
                 "ground-truth (the default with label images), noisy or onnx (the default without them)")
      ->check(CLI::IsMember(segmenterNames()));
  fe->add_option("--model", a->model, "ONNX model for --segmenter onnx (default: the shipped one)");
  CLI::Option* seed = fe->add_option("--seed", a->seed, "Seed of the noisy segmenter (default: the dataset's scenario seed)");
  fe->add_option("--calibration", a->calibration,
                 "A rig file or a ground-homography calibration (docs/frontend.md) instead of "
                 "the dataset's calibration/rig.yaml");
  addSurroundViewOptions(fe, &a->surround_view);
  fe->callback([=] {
    a->seed_given = seed->count() > 0;
    *action = [=] { return runFrontend(*a); };
  });

  auto sv = std::make_shared<SurroundViewArgs>();
  CLI::App* svc = app.add_subcommand(
      "surround-view", "The surround view of any images of a rig's cameras, no dataset needed; with a segmenter "
                       "(onnx by default) also the free-space mask, the virtual LiDAR scan and the ORB features");
  svc->add_option("IMAGES", sv->images, "One image per camera, in rig order, or CAMERA=FILE each")->required();
  svc->add_option("--rig", sv->rig, "A rig file or a ground-homography calibration")->required();
  svc->add_option("-o,--output", sv->output, "Output folder")->required();
  svc->add_option("--segmenter", sv->segmenter, "onnx (default) or none (the surround view only)")
      ->check(CLI::IsMember({"onnx", "none"}));
  svc->add_option("--model", sv->model, "ONNX model (default: the shipped one)");
  addSurroundViewOptions(svc, &sv->surround_view);
  svc->callback([=] {
    *action = [=] {
      requireWritableFolder(sv->output);
      return runSurroundView(*sv);
    };
  });
}

}  // namespace vilivo::cli
