// A real car's recording into the dataset format (docs/dataset-format.md), so that `vilivo run`
// takes it as it takes a rendered one. The recording (docs/real-data.md):
//
//   RECORDING/<camera>/<timestamp>.png|.jpg   one folder per rig camera, the file stem the capture
//                                             time (seconds, or nanoseconds: see TimeUnit)
//   CAN CSV                                   a header line naming the columns, then one message a
//                                             line: time (s), wheel_speed (m/s), and steering_angle
//                                             (rad) or steering_angle_deg, and/or yaw_rate (rad/s)
//                                             or yaw_rate_deg_s; other columns are ignored
//
// Frames follow the first camera's captures; each other camera contributes its capture nearest in
// time within max_skew_s, and a frame that lacks one is dropped (and counted). Images are copied
// byte for byte (all PNG or all JPEG); their size must be the rig camera's or a scale of it (the
// dataset's rig is then scaled to it). Where the CAN log has no steering angle it is derived from
// the yaw rate through the bicycle model (steer = atan(yaw_rate * wheelbase / speed), held below
// 0.3 m/s), and the report says so. The dataset has no labels, exact free space or ground truth;
// its manifest says so, and every file's SHA-256 is in it as in a rendered one.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "vilivo/core/can_sample.h"

#include "vilivo/core/rig.h"

namespace vilivo {

enum class TimeUnit { kAuto, kSeconds, kNanoseconds };  // auto: nanoseconds when above 1e12

struct RecordingImportOptions {
  std::string can_csv;        // the CAN log
  TimeUnit time_unit = TimeUnit::kAuto;
  double max_skew_s = 0.02;   // the most a camera's capture may differ from the frame's time
};

struct RecordingImportReport {
  size_t frames = 0;          // frames written
  size_t dropped = 0;         // first-camera captures without every other camera within the skew
  size_t can_messages = 0;
  bool steering_from_yaw_rate = false;
  double scale = 1.0;         // the images' size against the rig's
  double max_skew_s = 0.0;    // the largest skew among the frames written
};

// The CAN log's messages (the columns above); `from_yaw_rate` says whether the steering angle was
// derived from the yaw rate. Throws InputError naming `where`, the line and the column.
std::vector<CanSample> parseRecordingCan(const std::string& text, const std::string& where, double wheelbase,
                                         bool* from_yaw_rate);

// Throws InputError naming the folder, the file, the line or the column.
RecordingImportReport importRecording(const std::string& recording_dir, const Rig& rig,
                                      const RecordingImportOptions& options, const std::string& out_dir);

}  // namespace vilivo
