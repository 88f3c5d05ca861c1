// vilivo scene generate | scenario show | sim | export euroc: scenes, scenarios and datasets.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <opencv2/imgcodecs.hpp>

#include "cli/arguments.h"
#include "cli/commands.h"
#include "sim/trajectory/collision.h"
#include "sim/dataset/dataset_writer.h"
#include "sim/dataset/rendered_sequence.h"
#include "sim/scene/gltf_loader.h"
#include "sim/preview/render_comparison.h"
#include "sim/trajectory/scenario.h"
#include "sim/scene/scene_generator.h"
#include "sim/preview/scene_preview.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/dataset/dataset_verify.h"
#include "vilivo/dataset/euroc_export.h"
#include "vilivo/dataset/recording_import.h"
#include "vilivo/frontend/ground_homography.h"

namespace vilivo::cli {


void addSimCommands(CLI::App& app, Action* action) {
  // vilivo scene generate
  CLI::App* scene = app.add_subcommand("scene", "Procedural scenes (glTF)");
  scene->require_subcommand(1);
  struct GenArgs {
    std::string kind = "outdoor";
    uint64_t seed = 1;
    std::string output;
    int texture_size = 512;
  };
  auto gen = std::make_shared<GenArgs>();
  CLI::App* generate = scene->add_subcommand("generate", "Generate a parking lot, a garage or a Fig. 8 hard case");
  generate->add_option("--kind", gen->kind, "outdoor, indoor, scan_poor or feature_poor")->required();
  generate->add_option("--seed", gen->seed, "Seed of every random choice (textures, cars, trees)");
  generate->add_option("-o,--output", gen->output, "Scene file to write (.glb or .gltf)")->required();
  generate->add_option("--texture-size", gen->texture_size, "Ground texture size in pixels (64-1024)")
      ->check(CLI::Range(64, 1024));
  generate->callback([=] {
    *action = [=] {
      const auto kind = sim::generatedSceneKindFromName(gen->kind, "--kind");
      sim::GeneratorOptions o;
      o.texture_size = gen->texture_size;
      const sim::SceneBuilder b = sim::generateScene(kind, gen->seed, o);
      b.write(gen->output);
      std::printf("%s: %s scene, seed %llu, %zu meshes, %zu triangles\n", gen->output.c_str(),
                  sim::generatedSceneKindName(kind), static_cast<unsigned long long>(gen->seed), b.meshCount(),
                  b.triangleCount());
      return 0;
    };
  });

  // vilivo scene preview
  struct PreviewArgs {
    std::string scenario, output;
    double metres_per_pixel = 0.05, footprint_every_m = 4.0;
  };
  auto pv = std::make_shared<PreviewArgs>();
  CLI::App* preview = scene->add_subcommand(
      "preview", "Top-down picture of a scenario: the scene from above, the path, footprints at intervals, the start");
  preview->add_option("SCENARIO", pv->scenario, "Scenario YAML")->required();
  preview->add_option("-o,--output", pv->output, "PNG to write")->required();
  preview->add_option("--scale", pv->metres_per_pixel, "Metres per pixel (default 0.05)")->check(CLI::PositiveNumber);
  preview->add_option("--footprint-every", pv->footprint_every_m, "Metres of path between footprints (default 4)")
      ->check(CLI::PositiveNumber);
  preview->callback([=] {
    *action = [=] {
      const sim::Scenario s = sim::loadScenario(pv->scenario);
      const sim::Scene scene = sim::loadGltfScene(s.scene_path);
      sim::PreviewOptions o;
      o.metres_per_pixel = pv->metres_per_pixel;
      o.footprint_every_m = pv->footprint_every_m;
      const cv::Mat img = sim::renderScenePreview(scene, s, sim::buildTrajectory(s), o);
      std::vector<uchar> png;
      cv::imencode(".png", img, png);
      writeFileAtomic(pv->output, std::string(png.begin(), png.end()));
      std::printf("%s: %dx%d, %.3f m/px\n", pv->output.c_str(), img.cols, img.rows, o.metres_per_pixel);
      return 0;
    };
  });

  // vilivo scenario show
  CLI::App* scenario = app.add_subcommand("scenario", "Scenario files (docs/scenario-format.md)");
  scenario->require_subcommand(1);
  auto scenario_path = std::make_shared<std::string>();
  CLI::App* show = scenario->add_subcommand(
      "show", "Check a scenario (parse, speed profile, collisions) and print its length, duration and speeds");
  show->add_option("SCENARIO", *scenario_path, "Scenario YAML")->required();
  show->callback([=] {
    *action = [=] {
      const sim::Scenario s = sim::loadScenario(*scenario_path);
      const sim::AckermannTrajectory t = sim::buildTrajectory(s);
      const sim::Scene scene = sim::loadGltfScene(s.scene_path);
      sim::checkTrajectoryOnGround(t, sim::groundBounds(scene, s.scene_path), s.file);
      const sim::ObstacleMap obstacles(scene);
      if (s.check_collisions) sim::checkTrajectoryCollisions(t, obstacles, s.rig.vehicle, s.file);
      double min_clear = 1e9;
      for (const auto& st : t.samplesAlongPath(0.1))
        min_clear = std::min(min_clear, obstacles.clearance(st.pose, s.rig.vehicle));
      std::printf("%s: %zu manoeuvres, length %.3f m, duration %.2f s, mean speed %.4f m/s, max speed %.4f m/s, "
                  "lateral accel limit %.3f m/s^2, %zu camera frames at %.0f Hz, least clearance %.2f m\n",
                  s.name.c_str(), s.manoeuvres.size(), t.length(), t.duration(), t.meanSpeed(), t.maxSpeed(),
                  t.lateralAccel(), sim::cameraTimes(s, t).size(), s.camera_hz, min_clear);
      // The actors: each one's kind, model, when it moves and where it ends; and the check that
      // none meets the ego vehicle or (vehicles) the scene.
      if (!s.actors.empty()) {
        sim::Scene with_actors = scene;
        const sim::SceneActors actors = sim::addActors(s, t, &with_actors);
        for (const sim::ActorMotion& m : actors.motions()) {
          const SE2 a = m.groundPose(0.0), b = m.groundPose(m.endTime());
          std::printf("  actor %s: %s (%s), moves %.2f to %.2f s, from x %.2f y %.2f to x %.2f y %.2f\n",
                      m.spec().name.c_str(), m.spec().kind == sim::ActorSpec::Kind::kVehicle ? "vehicle" : "pedestrian",
                      m.spec().model.c_str(), m.spec().start_time_s, m.endTime(), a.x(), a.y(), b.x(), b.y());
        }
      }
      // The perturbations, one line each, and what the dropouts come to over these frames.
      std::istringstream lines(s.perturbations.summary());
      for (std::string line; std::getline(lines, line);) std::printf("  perturbation %s\n", line.c_str());
      if (s.perturbations.dropouts.active()) {
        const size_t frames = sim::cameraTimes(s, t).size();
        size_t kinds[4] = {};
        for (size_t f = 0; f < frames; ++f)
          for (size_t c = 0; c < s.rig.cameras.size(); ++c)
            ++kinds[static_cast<int>(s.perturbations.cameraFault(f, c, s.rig.cameras[c].name))];
        const size_t images = frames * s.rig.cameras.size();
        std::printf("  perturbation dropouts drawn: %zu missing, %zu frozen, %zu black of %zu camera images (%.2f %%)\n",
                    kinds[1], kinds[2], kinds[3], images, 100.0 * (kinds[1] + kinds[2] + kinds[3]) / images);
      }
      return 0;
    };
  });

  // vilivo scene crosscheck
  struct CrossArgs {
    std::string scenario, frames, resolution, images;
    size_t every = 25;
    bool lighting = false;
    double min_labels = 0.99, min_psnr = 30.0;
  };
  auto ca = std::make_shared<CrossArgs>();
  CLI::App* cross = scene->add_subcommand(
      "crosscheck",
      "Render frames of a scenario with both backends (embree, osmesa) and compare labels, RGB (PSNR) and free "
      "space; exit 1 when they disagree beyond the bounds");
  cross->add_option("SCENARIO", ca->scenario, "Scenario YAML")->required();
  cross->add_option("--frames", ca->frames, "A:B, the frames to compare (end exclusive; default all)");
  cross->add_option("--every", ca->every, "Compare every Nth frame (default 25)")->check(CLI::PositiveNumber);
  cross->add_option("--resolution", ca->resolution, "Image size WxH (the rig scaled, same aspect)");
  cross->add_flag("--lighting", ca->lighting, "Compare lit images (osmesa has no shadows; default: lighting off)");
  cross->add_option("--images", ca->images, "Folder for side-by-side images and differences");
  cross->add_option("--min-label-agreement", ca->min_labels, "Bound on label agreement away from edges (0.99)");
  cross->add_option("--min-psnr", ca->min_psnr, "Bound on RGB PSNR in dB (30)");
  cross->callback([=] {
    *action = [=] {
      sim::CrossCheckOptions o;
      if (!ca->frames.empty()) parseFrames(ca->frames, &o.first_frame, &o.end_frame);
      parseResolution(ca->resolution, &o.width, &o.height);
      o.every = ca->every;
      o.lighting = ca->lighting;
      o.images_dir = ca->images;
      const sim::Scenario s = sim::loadScenario(ca->scenario);
      // The cross-check compares the two renderers on the scene and the rig as they are: the
      // osmesa backend draws no moving actors, and a perturbation is the same for both.
      if (!s.actors.empty() || s.perturbations.anyCamera())
        std::fprintf(stderr, "note: %s: compared without its actors and camera perturbations (the static scene, the calibrated rig)\n",
                     s.file.c_str());
      const std::vector<sim::CrossCheckFrame> frames = sim::crossCheck(s, o);
      std::printf("%8s %10s %10s %10s %10s %10s\n", "frame", "labels", "PSNR dB", "free", "embree ms", "osmesa ms");
      bool ok = !frames.empty();
      std::vector<double> te, to;
      for (const sim::CrossCheckFrame& f : frames) {
        const sim::RenderAgreement& a = f.agreement;
        std::printf("%8zu %9.3f%% %10.2f %9.3f%% %10.1f %10.1f\n", f.frame, 100.0 * a.label_agreement,
                    a.rgb_psnr_db, 100.0 * a.free_space_agreement, f.embree_ms, f.osmesa_ms);
        ok = ok && a.label_agreement >= ca->min_labels && a.rgb_psnr_db >= ca->min_psnr &&
             a.free_space_agreement >= ca->min_labels;
        te.push_back(f.embree_ms);
        to.push_back(f.osmesa_ms);
      }
      if (!frames.empty()) {
        std::sort(te.begin(), te.end());
        std::sort(to.begin(), to.end());
        std::printf("median frame: embree %.1f ms (%.2f frames/s), osmesa %.1f ms (%.2f frames/s)\n",
                    te[te.size() / 2], 1000.0 / te[te.size() / 2], to[to.size() / 2], 1000.0 / to[to.size() / 2]);
      }
      std::printf("%s\n", ok ? "agree" : "DISAGREE");
      return ok ? 0 : 1;
    };
  });

  // vilivo sim
  struct SimArgs {
    std::string scenario, output, frames, resolution, renderer = "embree";
    int threads = 0;
  };
  auto sa = std::make_shared<SimArgs>();
  CLI::App* simc = app.add_subcommand(
      "sim", "Render a scenario into a dataset (docs/dataset-format.md); resumes an interrupted render");
  simc->add_option("SCENARIO", sa->scenario, "Scenario YAML")->required();
  simc->add_option("-o,--output", sa->output, "Dataset folder")->required();
  simc->add_option("--frames", sa->frames, "Render only frames A:B (B exclusive), to split a render");
  simc->add_option("--threads", sa->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  simc->add_option("--resolution", sa->resolution, "Image size WxH (the rig scaled, same aspect)");
  simc->add_option("--renderer", sa->renderer,
                   "embree (the reference, with shadows) or osmesa (OpenGL cube faces, no shadows)");
  simc->callback([=] {
    *action = [=] {
      sim::WriterOptions o;
      if (!sa->frames.empty()) parseFrames(sa->frames, &o.first_frame, &o.end_frame);
      parseResolution(sa->resolution, &o.width, &o.height);
      o.threads = sa->threads;
      o.renderer = sim::parseRendererBackend(sa->renderer);
      o.progress = ::isatty(2) != 0;
      const sim::Scenario s = sim::loadScenario(sa->scenario);
      const sim::WriterResult r = sim::writeDataset(s, sa->output, o);
      std::printf("%s: %zu frames in the scenario, %zu rendered (%.1f frames/s; %.1f after %.1f s of set-up), %zu already there; %s\n",
                  sa->output.c_str(), r.frames, r.rendered, r.seconds > 0 ? r.rendered / r.seconds : 0.0,
                  r.frames_seconds > 0 ? r.rendered / r.frames_seconds : 0.0, r.seconds - r.frames_seconds, r.skipped,
                  r.complete ? "complete (manifest.json written)" : "incomplete (no manifest yet)");
      return 0;
    };
  });

  // vilivo dataset verify
  CLI::App* dataset = app.add_subcommand("dataset", "Datasets as files");
  dataset->require_subcommand(1);
  auto verify_dir = std::make_shared<std::string>();
  CLI::App* verify = dataset->add_subcommand(
      "verify", "Check a dataset against its manifest: schema, every file listed, every SHA-256");
  verify->add_option("DATASET", *verify_dir, "Dataset folder")->required();
  verify->callback([=] {
    *action = [=] {
      const DatasetVerification v = verifyDataset(*verify_dir);
      std::printf("%s: %zu files of %zu frames match manifest.json\n", verify_dir->c_str(), v.files, v.frames);
      return 0;
    };
  });

  struct ImportArgs {
    std::string recording, rig, can, output, time_unit = "auto";
    double max_skew_ms = 20.0;
  };
  auto ia = std::make_shared<ImportArgs>();
  CLI::App* imp = dataset->add_subcommand(
      "import", "A recording (a folder of timestamped images per camera and a CAN CSV, docs/real-data.md) into the "
                "dataset format, so that `vilivo run` takes it");
  imp->add_option("RECORDING", ia->recording, "Recording folder: RECORDING/<camera>/<time>.png|jpg")->required();
  imp->add_option("--rig", ia->rig, "The car's rig file (or a ground-homography calibration)")->required();
  imp->add_option("--can", ia->can, "CAN CSV: time, wheel_speed, steering_angle[_deg] and/or yaw_rate[_deg_s]")->required();
  imp->add_option("--time-unit", ia->time_unit, "Unit of the image file names' times: auto (default), s or ns")
      ->check(CLI::IsMember({"auto", "s", "ns"}));
  imp->add_option("--max-skew-ms", ia->max_skew_ms, "Most a camera's capture may differ from the frame's (default 20)")
      ->check(CLI::Range(0.0, 1000.0));
  imp->add_option("-o,--output", ia->output, "Dataset folder to write")->required();
  imp->callback([=] {
    *action = [=] {
      requireWritableFolder(ia->output);
      for (const auto& e : std::filesystem::directory_iterator(ia->output)) {
        const std::string n = e.path().filename().string();
        if (n != "cameras" && n != "calibration" && n != "frames.csv" && n != "odometry.csv" && n != "manifest.json")
          throw InputError(ia->output, "-o", "an empty folder or an earlier import's", "'" + n + "' in it");
      }
      RecordingImportOptions o;
      o.can_csv = ia->can;
      o.time_unit = ia->time_unit == "s" ? TimeUnit::kSeconds : ia->time_unit == "ns" ? TimeUnit::kNanoseconds : TimeUnit::kAuto;
      o.max_skew_s = ia->max_skew_ms * 1e-3;
      const RecordingImportReport r = importRecording(ia->recording, loadSurroundCalibration(ia->rig), o, ia->output);
      std::printf("%s: %zu frames (%zu dropped: a camera without a capture within %.0f ms; largest skew kept %.1f ms), "
                  "%zu CAN messages%s%s\n",
                  ia->output.c_str(), r.frames, r.dropped, ia->max_skew_ms, 1e3 * r.max_skew_s, r.can_messages,
                  r.steering_from_yaw_rate ? "; steering angle derived from the yaw rate (bicycle model)" : "",
                  std::abs(r.scale - 1.0) > 1e-9 ? "; rig scaled to the images" : "");
      return 0;
    };
  });

  // vilivo export euroc
  CLI::App* exp = app.add_subcommand("export", "Export a dataset for other estimators");
  exp->require_subcommand(1);
  struct ExportArgs {
    std::string dataset, camera, output;
    bool no_verify = false;
    long long epoch_ns = EurocExportOptions{}.epoch_ns;
  };
  auto ea = std::make_shared<ExportArgs>();
  CLI::App* euroc = exp->add_subcommand("euroc", "One camera in the EuRoC layout with a Kalibr camchain");
  euroc->add_option("DATASET", ea->dataset, "Dataset folder")->required();
  euroc->add_option("--camera", ea->camera, "Camera name (front, rear, left, right)")->required();
  euroc->add_option("-o,--output", ea->output, "Output folder")->required();
  addNoVerifyOption(euroc, &ea->no_verify);
  euroc->add_option("--epoch-ns", ea->epoch_ns,
                    "Added to every time, in ns (default 1600000000000000000: 2020-09-13; 0 keeps the dataset's)")
      ->check(CLI::Range(0LL, 4000000000LL * 1000000000LL));
  euroc->callback([=] {
    *action = [=] {
      const DatasetReader d(ea->dataset, /*allow_incomplete=*/false, /*verify=*/!ea->no_verify);
      requireWritableFolder(ea->output);
      EurocExportOptions eo;
      eo.epoch_ns = ea->epoch_ns;
      const EurocExportReport r = exportEuroc(d, ea->camera, ea->output, eo);
      std::printf("%s: %zu frames of camera %s as %s", ea->output.c_str(), r.frames, ea->camera.c_str(),
                  r.camera_model.c_str());
      if (r.fitted)
        std::printf(" (Kannala-Brandt fitted to the radial_poly lens: rms %.3f px, max %.3f px over the field of view)",
                    r.fit_rms_px, r.fit_max_px);
      std::printf("\n");
      if (r.orbslam3_settings)
        std::printf("%s/orbslam3.yaml, timestamps.txt: ORB-SLAM3's settings and times; mask.png: the circle of %.1f px "
                    "a KB8 model can use (theta <= 90 deg); groundtruth_camera.tum: the camera's poses T_W_C\n",
                    ea->output.c_str(), r.kb8_radius_px);
      return 0;
    };
  });
}

}  // namespace vilivo::cli
