#include "sim/dataset/dataset_writer.h"
#include "sim/dataset/rendered_sequence.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sim/trajectory/collision.h"
#include "sim/scene/gltf_loader.h"
#include "sim/render/renderer.h"
#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/core/progress.h"
#include "vilivo/core/tum.h"
#include "vilivo/dataset/dataset_files.h"
#include "vilivo/dataset/png_encoder.h"

namespace vilivo::sim {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

struct FrameFile {
  std::string rel;  // path relative to the dataset folder
  const cv::Mat* image;
  bool lossy;
};

// The camera image a dropout leaves missing has no file (the manifest's dropped_images lists it).
bool imageDropped(const Scenario& s, size_t frame, size_t camera, const std::string& name) {
  return s.perturbations.cameraFault(frame, camera, name) == CameraFault::kMissing;
}

std::vector<std::string> frameFiles(const Rig& rig, const Scenario& s, size_t frame) {
  std::vector<std::string> out;
  const std::string stem = frameStem(frame);
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const RigCamera& c = rig.cameras[i];
    if (!imageDropped(s, frame, i, c.name)) out.push_back("cameras/" + c.name + "/rgb/" + stem + "." + s.output.rgb_format);
    out.push_back("cameras/" + c.name + "/label/" + stem + ".png");
    if (s.output.depth) out.push_back("cameras/" + c.name + "/range/" + stem + ".png");
  }
  out.push_back("free_space/" + stem + ".png");
  return out;
}

// Whether an image file ends as a whole one does: a PNG with its IEND chunk, a JPEG with its EOI
// marker. A file cut short (a disk that filled, a copy interrupted) does not.
bool imageFileEnds(const fs::path& path, uintmax_t size) {
  static const unsigned char kPngEnd[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  const bool png = path.extension() == ".png";
  const size_t need = png ? sizeof kPngEnd : 2;
  if (size < need) return false;
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(size - need));
  unsigned char tail[12] = {};
  in.read(reinterpret_cast<char*>(tail), static_cast<std::streamsize>(need));
  if (!in) return false;
  if (png) return std::memcmp(tail, kPngEnd, sizeof kPngEnd) == 0;
  return tail[0] == 0xFF && tail[1] == 0xD9;
}

// A frame is complete when all of its files exist, none is empty (an empty file is what a power
// cut can leave behind a rename whose data never reached the disk) and each image ends as a whole
// one does; a frame that is not is rendered again on resume.
bool frameComplete(const std::string& dir, const std::vector<std::string>& files) {
  std::error_code ec;
  for (const auto& f : files) {
    const fs::path path = fs::path(dir) / f;
    const auto size = fs::file_size(path, ec);
    if (ec || size == 0 || !imageFileEnds(path, size)) return false;
  }
  return true;
}

// Atomic against a killed process: a temporary beside the target, renamed over it. Without the
// fsync of writeFileAtomic (9 fsyncs a frame cost more than the encoding); the folder is synced
// once before the manifest is written.
void writeFrameFile(const std::string& path, const std::vector<uchar>& bytes) {
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(path, "", "a writable location", std::strerror(errno));
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw InputError(path, "", "a complete write", why);
    }
    done += static_cast<size_t>(w);
  }
  if (::close(fd) != 0 || ::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw InputError(path, "", "a complete write", why);
  }
}

// An advisory lock on DIR/.vilivo-sim.lock (flock, released by the kernel when the process dies),
// holding the writer's pid; removed when the writer is done.
class DatasetLock final {
 public:
  explicit DatasetLock(const std::string& dir) : path_((fs::path(dir) / ".vilivo-sim.lock").string()) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(dir, "-o", "a folder where a lock file can be made", std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      char buf[32] = {};
      const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
      ::close(fd_);
      fd_ = -1;
      throw InputError(dir, "-o", "a dataset folder that no other `vilivo sim` is writing",
                       "locked by pid " + std::string(n > 0 ? buf : "?") + " (" + path_ + ")");
    }
    const std::string pid = std::to_string(::getpid());
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
      // The lock holds without the pid; only the message of a second writer is poorer.
    }
  }
  ~DatasetLock() {
    if (fd_ < 0) return;
    ::unlink(path_.c_str());
    ::close(fd_);
  }
  DatasetLock(const DatasetLock&) = delete;
  DatasetLock& operator=(const DatasetLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

// Leftovers of a killed run: temporaries of writeFileAtomic.
void removeTemporaries(const std::string& dir) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file() && it->path().filename().string().find(".tmp.") != std::string::npos)
      stale.push_back(it->path());
  for (const auto& p : stale) fs::remove(p, ec);
}

}  // namespace

WriterResult writeDataset(const Scenario& scenario, const std::string& dir, const WriterOptions& options) {
  const auto t_start = Clock::now();
  std::unique_ptr<tbb::global_control> threads;
  if (options.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, options.threads);

  Scene scene = loadGltfScene(scenario.scene_path);
  const std::string scene_sha = sha256File(scenario.scene_path);
  const ScenarioSequence sequence = buildSequence(scenario, scene, options.width, options.height);
  const Rig& rig = sequence.rig;
  const std::vector<double>& times = sequence.times;
  const size_t n = times.size();
  const Trajectory& gt = sequence.ground_truth;
  const std::vector<CanSample>& can = sequence.can;
  const SceneActors actors = addActors(scenario, sequence.trajectory, &scene);

  // The fixed files.
  const std::vector<std::pair<std::string, std::string>> fixed = {
      {"scenario.yaml", scenario.text},
      {"calibration/rig.yaml", formatRig(rig)},
      {"frames.csv", formatFramesCsv(times)},
      {"groundtruth.tum", formatTum(gt)},
      {"odometry.csv", formatOdometryCsv(can)},
      {"renderer.txt", rendererBackendName(options.renderer) + "\n"},
      // The scene file's hash: a resume after the scene was regenerated is refused.
      {"scene.sha256", scene_sha + "  " + fs::path(scenario.scene_path).filename().string() + "\n"},
  };
  const std::string scenario_sha = sha256Hex(scenario.text);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw InputError(dir, "-o", "a folder that can be created", ec.message());
  // One writer at a time: a second `vilivo sim` into the same folder is refused, naming the first.
  const DatasetLock lock(dir);
  // Every kept file is checked before any is written: a folder that holds another dataset (or
  // anything else) is refused untouched.
  for (const auto& [rel, content] : fixed) {
    const std::string path = (fs::path(dir) / rel).string();
    if (fs::exists(path) && readFile(path) != content)
      throw InputError(path, "", "the file of the same scenario and options (to resume a render)",
                       "a different file: this folder holds another dataset; choose another -o");
  }
  WriterResult result;
  result.frames = n;
  const std::string manifest_path = (fs::path(dir) / "manifest.json").string();
  if (fs::exists(manifest_path)) {
    result.complete = true;
    result.skipped = n;
    return result;
  }
  for (const auto& [rel, content] : fixed) {
    const std::string path = (fs::path(dir) / rel).string();
    if (!fs::exists(path)) writeFileAtomic(path, content);
  }
  removeTemporaries(dir);

  // Frames still to render.
  const size_t a = std::min(options.first_frame, n), b = std::min(options.end_frame, n);
  std::vector<size_t> todo;
  for (size_t f = a; f < b; ++f)
    if (!frameComplete(dir, frameFiles(rig, scenario, f))) todo.push_back(f);
  result.skipped = (b - a) - todo.size();

  if (!todo.empty()) {
    RenderOptions render_options = renderOptions(scenario);
    render_options.backend = options.renderer;
    render_options.moving_meshes = actors.movingMeshes();
    const std::unique_ptr<FrameRenderer> renderer = makeRenderer(scene, rig, render_options);
    const auto prepare = [&](size_t f) {
      if (actors.empty()) return;
      actors.poseAt(times[f], &scene);
      renderer->updateMovingMeshes();
    };
    Poses poses;
    for (const StampedPose& p : gt) poses.push_back(p.T_W_B);
    const FrameDelivery delivery{*renderer, scenario.perturbations, rig, scene, poses, times, prepare};
    const auto t_frames = Clock::now();
    const std::vector<int> jpg = {cv::IMWRITE_JPEG_QUALITY, scenario.output.jpeg_quality};
    size_t next = 0, done = 0;
    double render_seconds = 0.0;
    ProgressBar bar("frames", todo.size(), options.progress);
    struct Item {
      size_t frame;
      RenderedFrame images;
    };
    const size_t tokens = static_cast<size_t>(std::max(2, tbb::this_task_arena::max_concurrency() + 1));
    tbb::parallel_pipeline(
        tokens,
        tbb::make_filter<void, std::shared_ptr<Item>>(
            tbb::filter_mode::serial_in_order,
            [&](tbb::flow_control& fc) -> std::shared_ptr<Item> {
              if (next >= todo.size()) {
                fc.stop();
                return nullptr;
              }
              auto item = std::make_shared<Item>();
              item->frame = todo[next++];
              const auto r0 = Clock::now();
              item->images = delivery.deliver(item->frame);
              render_seconds += std::chrono::duration<double>(Clock::now() - r0).count();
              return item;
            }) &
            tbb::make_filter<std::shared_ptr<Item>, size_t>(
                tbb::filter_mode::parallel,
                [&](std::shared_ptr<Item> item) -> size_t {
                  const std::vector<std::string> rels = frameFiles(rig, scenario, item->frame);
                  std::vector<const cv::Mat*> mats;
                  std::vector<bool> lossy;
                  for (const CameraImages& c : item->images.cameras) {
                    if (!c.rgb.empty()) {  // a missing image has no file
                      mats.push_back(&c.rgb);
                      lossy.push_back(scenario.output.rgb_format == "jpg");
                    }
                    mats.push_back(&c.label);
                    lossy.push_back(false);
                    if (scenario.output.depth) {
                      mats.push_back(&c.range_mm);
                      lossy.push_back(false);
                    }
                  }
                  mats.push_back(&item->images.free_space);
                  lossy.push_back(false);
                  VILIVO_CHECK(mats.size() == rels.size());
                  tbb::parallel_for(size_t(0), mats.size(), [&](size_t i) {
                    std::vector<uchar> buf;
                    if (lossy[i])
                      cv::imencode(".jpg", *mats[i], buf, jpg);
                    else
                      buf = encodePng(*mats[i], scenario.output.png_compression);
                    writeFrameFile((fs::path(dir) / rels[i]).string(), buf);
                  });
                  return item->frame;
                }) &
            tbb::make_filter<size_t, void>(tbb::filter_mode::serial_in_order, [&](size_t) {
              bar.update(++done);
            }));
    bar.finish();
    result.frames_seconds = std::chrono::duration<double>(Clock::now() - t_frames).count();
    result.rendered = done;
    result.render_seconds = render_seconds;
  }

  // The manifest, once every frame of the scenario is there. Frames a..b-1 are: each was kept
  // whole or has just been written; the others (another run's share of a split render) are checked.
  bool all = true;
  for (size_t f = 0; f < n && all; ++f)
    if (f < a || f >= b) all = frameComplete(dir, frameFiles(rig, scenario, f));
  if (all) {
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      ::syncfs(dfd);
      ::close(dfd);
    }
    std::vector<std::string> rels;
    for (const auto& [rel, content] : fixed) rels.push_back(rel);
    for (size_t f = 0; f < n; ++f)
      for (auto& r : frameFiles(rig, scenario, f)) rels.push_back(r);
    std::vector<std::string> sums(rels.size());
    tbb::parallel_for(size_t(0), rels.size(), [&](size_t i) { sums[i] = sha256File((fs::path(dir) / rels[i]).string()); });
    nlohmann::json m;
    m["format"] = kDatasetFormat;
    m["version"] = kDatasetVersion;
    m["scenario"] = scenario.name;
    m["scenario_sha256"] = scenario_sha;
    m["scene_sha256"] = scene_sha;
    m["frames"] = n;
    std::vector<std::string> cams;
    for (const RigCamera& c : rig.cameras) cams.push_back(c.name);
    m["cameras"] = cams;
    m["resolution"] = {rig.cameras.front().model->width(), rig.cameras.front().model->height()};
    m["rgb_format"] = scenario.output.rgb_format;
    m["depth"] = scenario.output.depth;
    m["renderer"] = rendererBackendName(options.renderer);
    if (scenario.perturbations.any()) {
      m["perturbations"] = scenario.perturbations.toJson();
      std::vector<std::string> dropped;
      for (size_t f = 0; f < n; ++f)
        for (size_t c = 0; c < rig.cameras.size(); ++c)
          if (imageDropped(scenario, f, c, rig.cameras[c].name))
            dropped.push_back("cameras/" + rig.cameras[c].name + "/rgb/" + frameStem(f) + "." + scenario.output.rgb_format);
      m["dropped_images"] = dropped;
    }
    nlohmann::json files = nlohmann::json::object();
    for (size_t i = 0; i < rels.size(); ++i) files[rels[i]] = sums[i];
    m["files"] = files;
    writeFileAtomic(manifest_path, m.dump(2) + "\n");
    result.complete = true;
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  return result;
}

}  // namespace vilivo::sim
