#include "vilivo/dataset/recording_import.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/dataset/dataset_files.h"
#include "vilivo/dataset/png_decoder.h"

namespace vilivo {

namespace fs = std::filesystem;

namespace {

struct Capture {
  double t = 0.0;
  fs::path file;
};

double parseTime(const std::string& stem, TimeUnit unit, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(stem.c_str(), &end);
  if (stem.empty() || end != stem.c_str() + stem.size() || !std::isfinite(v) || v < 0)
    throw InputError(where, "file name", "the capture time as the file's stem (e.g. 1640995200.033.png)",
                     "'" + stem + "'");
  const bool ns = unit == TimeUnit::kNanoseconds || (unit == TimeUnit::kAuto && v > 1e12);
  return ns ? v * 1e-9 : v;
}

// The width and height of a PNG or JPEG from its header (no decode).
bool imageSize(const std::string& bytes, int* w, int* h) {
  const auto u8 = [&](size_t i) { return static_cast<unsigned>(static_cast<unsigned char>(bytes[i])); };
  if (bytes.size() >= 24 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    *w = static_cast<int>(u8(16) << 24 | u8(17) << 16 | u8(18) << 8 | u8(19));
    *h = static_cast<int>(u8(20) << 24 | u8(21) << 16 | u8(22) << 8 | u8(23));
    return *w > 0 && *h > 0;
  }
  if (bytes.size() >= 4 && u8(0) == 0xFF && u8(1) == 0xD8) {
    size_t i = 2;
    while (i + 9 < bytes.size()) {
      if (u8(i) != 0xFF) return false;
      const unsigned marker = u8(i + 1);
      const size_t len = u8(i + 2) << 8 | u8(i + 3);
      if ((marker >= 0xC0 && marker <= 0xC3) || (marker >= 0xC5 && marker <= 0xC7) || (marker >= 0xC9 && marker <= 0xCB) ||
          (marker >= 0xCD && marker <= 0xCF)) {
        *h = static_cast<int>(u8(i + 5) << 8 | u8(i + 6));
        *w = static_cast<int>(u8(i + 7) << 8 | u8(i + 8));
        return *w > 0 && *h > 0;
      }
      i += 2 + len;
    }
  }
  return false;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\r')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  return out;
}

}  // namespace

std::vector<CanSample> parseRecordingCan(const std::string& text, const std::string& path, double wheelbase,
                                         bool* from_yaw) {
  std::stringstream in(text);
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, "", "a header line naming the columns", "an empty file");
  const std::vector<std::string> header = split(line);
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  const auto find = [&](std::initializer_list<const char*> names) -> std::pair<long, double> {
    for (const char* n : names)
      if (col.count(n)) return {static_cast<long>(col[n]), std::string(n).find("_deg") != std::string::npos ? M_PI / 180 : 1.0};
    return {-1, 1.0};
  };
  const auto t_col = find({"time", "timestamp"});
  const auto v_col = find({"wheel_speed"});
  const auto s_col = find({"steering_angle", "steering_angle_deg"});
  const auto y_col = find({"yaw_rate", "yaw_rate_deg_s"});
  if (t_col.first < 0) throw InputError(path + ":1", "time", "a column named time (seconds)");
  if (v_col.first < 0) throw InputError(path + ":1", "wheel_speed", "a column named wheel_speed (m/s)");
  if (s_col.first < 0 && y_col.first < 0)
    throw InputError(path + ":1", "steering_angle", "a steering_angle (rad), steering_angle_deg, yaw_rate (rad/s) or yaw_rate_deg_s column");
  *from_yaw = s_col.first < 0;
  std::vector<CanSample> can;
  size_t line_no = 1;
  double held_steer = 0.0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = split(line);
    const auto value = [&](const std::pair<long, double>& c, const char* name) {
      if (c.first < 0) return 0.0;
      const size_t i = static_cast<size_t>(c.first);
      char* end = nullptr;
      const double v = i < cells.size() ? std::strtod(cells[i].c_str(), &end) : NAN;
      if (i >= cells.size() || end != cells[i].c_str() + cells[i].size() || !std::isfinite(v))
        throw InputError(path + ":" + std::to_string(line_no), name, "a finite number", "'" + line + "'");
      return v * c.second;
    };
    CanSample s;
    s.timestamp = value(t_col, "time");
    s.wheel_speed = value(v_col, "wheel_speed");
    s.yaw_rate = value(y_col, "yaw_rate");
    if (s_col.first >= 0) {
      s.steering_angle = value(s_col, "steering_angle");
    } else {
      if (std::abs(s.wheel_speed) > 0.3) held_steer = std::atan(s.yaw_rate * wheelbase / s.wheel_speed);
      s.steering_angle = held_steer;
    }
    // The dataset's physical limits (dataset_files.h), with this file's line.
    const std::string at = path + ":" + std::to_string(line_no);
    if (!(std::abs(s.wheel_speed) <= kMaxWheelSpeed))
      throw InputError(at, "wheel_speed", "a speed within " + std::to_string(static_cast<int>(kMaxWheelSpeed)) + " m/s",
                       "'" + line + "'");
    if (!(std::abs(s.steering_angle) <= kMaxSteeringAngle))
      throw InputError(at, "steering_angle", "an angle within 1.5 rad", "'" + line + "'");
    if (!(std::abs(s.yaw_rate) <= kMaxYawRate))
      throw InputError(at, "yaw_rate", "a rate within 10 rad/s", "'" + line + "'");
    if (!can.empty() && !(s.timestamp > can.back().timestamp))
      throw InputError(path + ":" + std::to_string(line_no), "time", "times that increase", "'" + line + "'");
    can.push_back(s);
  }
  if (can.empty()) throw InputError(path, "", "CAN messages after the header", "none");
  return can;
}

RecordingImportReport importRecording(const std::string& dir, const Rig& rig_in, const RecordingImportOptions& o,
                                      const std::string& out) {
  if (!fs::is_directory(dir)) throw InputError(dir, "", "a recording folder (one folder of images per camera)", "no such folder");
  if (rig_in.cameras.empty()) throw InputError(dir, "rig", "a rig with cameras");
  RecordingImportReport report;
  // The captures of every camera, by time.
  std::vector<std::vector<Capture>> caps(rig_in.cameras.size());
  std::string ext;
  for (size_t c = 0; c < rig_in.cameras.size(); ++c) {
    const fs::path folder = fs::path(dir) / rig_in.cameras[c].name;
    if (!fs::is_directory(folder))
      throw InputError(folder.string(), "", "a folder of images for camera '" + rig_in.cameras[c].name + "'", "none");
    for (const auto& e : fs::directory_iterator(folder)) {
      if (!e.is_regular_file()) continue;
      std::string x = e.path().extension().string();
      std::transform(x.begin(), x.end(), x.begin(), [](unsigned char ch) { return std::tolower(ch); });
      if (x == ".jpeg") x = ".jpg";
      if (x != ".png" && x != ".jpg") continue;
      if (ext.empty()) ext = x;
      if (x != ext)
        throw InputError(e.path().string(), "", "images of one format (the first is " + ext.substr(1) + ")", x.substr(1));
      caps[c].push_back({parseTime(e.path().stem().string(), o.time_unit, e.path().string()), e.path()});
    }
    if (caps[c].empty()) throw InputError(folder.string(), "", "PNG or JPEG images named by their capture time", "none");
    std::sort(caps[c].begin(), caps[c].end(), [](const Capture& a, const Capture& b) { return a.t < b.t; });
    for (size_t i = 1; i < caps[c].size(); ++i)
      if (!(caps[c][i].t > caps[c][i - 1].t))
        throw InputError(caps[c][i].file.string(), "file name", "one capture per time", "a second at " + caps[c][i].file.stem().string());
  }
  // Frames on the first camera's times, the nearest capture of each other camera.
  std::vector<double> times;
  std::vector<std::vector<const Capture*>> frames;
  for (const Capture& first : caps[0]) {
    std::vector<const Capture*> f{&first};
    double skew = 0.0;
    for (size_t c = 1; c < caps.size() && f.size() == c; ++c) {
      const auto it = std::lower_bound(caps[c].begin(), caps[c].end(), first.t,
                                       [](const Capture& a, double t) { return a.t < t; });
      const Capture* best = nullptr;
      if (it != caps[c].end()) best = &*it;
      if (it != caps[c].begin() && (!best || first.t - std::prev(it)->t < best->t - first.t)) best = &*std::prev(it);
      if (best && std::abs(best->t - first.t) <= o.max_skew_s) {
        f.push_back(best);
        skew = std::max(skew, std::abs(best->t - first.t));
      }
    }
    if (f.size() != caps.size()) {
      ++report.dropped;
      continue;
    }
    report.max_skew_s = std::max(report.max_skew_s, skew);
    times.push_back(first.t);
    frames.push_back(f);
  }
  if (frames.empty()) throw InputError(dir, "", "frames where every camera has a capture within the skew", "none");
  // The images' size: the rig's, or one scale of it for every camera.
  Rig rig = rig_in;
  double scale = 0.0;
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    const std::string bytes = readFile(frames[0][c]->file.string());
    int w = 0, h = 0;
    if (!imageSize(bytes, &w, &h))
      throw InputError(frames[0][c]->file.string(), "", "a PNG or JPEG image", "no image header");
    const RigCamera& cam = rig.cameras[c];
    const double s = static_cast<double>(w) / cam.model->width();
    if (std::abs(s * cam.model->height() - h) > 0.5 || (scale > 0 && std::abs(s - scale) > 1e-9))
      throw InputError(frames[0][c]->file.string(), "camera " + cam.name,
                       std::to_string(cam.model->width()) + "x" + std::to_string(cam.model->height()) +
                           " pixels (the rig's), or one scale of the rig for every camera",
                       std::to_string(w) + "x" + std::to_string(h));
    scale = s;
  }
  if (std::abs(scale - 1.0) > 1e-9) rig = rig.scaled(scale);
  report.scale = scale;
  // The CAN log, which must cover the frames.
  const std::vector<CanSample> can =
      parseRecordingCan(readFile(o.can_csv), o.can_csv, rig.vehicle.wheelbase, &report.steering_from_yaw_rate);
  report.can_messages = can.size();
  if (can.front().timestamp > times.front() + 0.1 || can.back().timestamp < times.back() - 0.1)
    throw InputError(o.can_csv, "time", "CAN messages from the first frame to the last (" + std::to_string(times.front()) +
                                            " to " + std::to_string(times.back()) + " s)",
                     std::to_string(can.front().timestamp) + " to " + std::to_string(can.back().timestamp) + " s");
  // The dataset: images byte for byte, then the text files, the manifest last.
  nlohmann::json files = nlohmann::json::object();
  const auto put = [&](const std::string& rel, const std::string& bytes) {
    writeFileAtomic((fs::path(out) / rel).string(), bytes);
    files[rel] = sha256Hex(bytes);
  };
  for (const RigCamera& cam : rig.cameras) fs::create_directories(fs::path(out) / "cameras" / cam.name / "rgb");
  fs::create_directories(fs::path(out) / "calibration");
  for (size_t f = 0; f < frames.size(); ++f)
    for (size_t c = 0; c < rig.cameras.size(); ++c) {
      const std::string bytes = readFile(frames[f][c]->file.string());
      int w = 0, h = 0;
      if (!imageSize(bytes, &w, &h) || w != rig.cameras[c].model->width() || h != rig.cameras[c].model->height())
        throw InputError(frames[f][c]->file.string(), "camera " + rig.cameras[c].name,
                         "an image of the camera's " + std::to_string(rig.cameras[c].model->width()) + "x" +
                             std::to_string(rig.cameras[c].model->height()) + " pixels");
      put("cameras/" + rig.cameras[c].name + "/rgb/" + frameStem(f) + ext, bytes);
    }
  put("calibration/rig.yaml", formatRig(rig));
  put("frames.csv", formatFramesCsv(times));
  put("odometry.csv", formatOdometryCsv(can));  // within the dataset's limits: parseRecordingCan checked them
  nlohmann::json m;
  m["format"] = kDatasetFormat;
  m["version"] = kDatasetVersion;
  m["frames"] = frames.size();
  std::vector<std::string> names;
  for (const RigCamera& cam : rig.cameras) names.push_back(cam.name);
  m["cameras"] = names;
  m["rgb_format"] = ext.substr(1);
  m["source"] = "recording";
  m["labels"] = false;
  m["free_space"] = false;
  m["ground_truth"] = false;
  m["files"] = files;
  writeFileAtomic((fs::path(out) / "manifest.json").string(), m.dump(2) + "\n");
  report.frames = frames.size();
  return report;
}

}  // namespace vilivo
