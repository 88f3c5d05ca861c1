// The text files of a dataset (docs/dataset-format.md), formatted and parsed in one place so that
// the simulator's writer and DatasetReader agree byte for byte; and SHA-256 for the manifest.
//
// vilivo/dataset is the dataset contract: the files, the manifest, the frame source and the PNG
// codecs that the simulator (sim/dataset/) writes and the odometry reads. It belongs to neither side
// and includes only vilivo/core (scripts/check_layers.cmake fails the build otherwise).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "vilivo/dataset/dataset_reader.h"

namespace vilivo {

inline constexpr const char* kDatasetFormat = "vilivo-dataset";
inline constexpr int kDatasetVersion = 1;

// frames.csv: "frame,timestamp" then one line a frame.
std::string formatFramesCsv(const std::vector<double>& timestamps);
std::vector<double> parseFramesCsv(const std::string& text, const std::string& where);
// odometry.csv: "timestamp,wheel_speed,steering_angle,yaw_rate" then one line a message; values
// beyond physical limits (below) are refused with the line.
inline constexpr double kMaxWheelSpeed = 100.0;    // m/s
inline constexpr double kMaxSteeringAngle = 1.5;   // rad
inline constexpr double kMaxYawRate = 10.0;        // rad/s
std::string formatOdometryCsv(const std::vector<CanSample>& samples);
std::vector<CanSample> parseOdometryCsv(const std::string& text, const std::string& where);

// The SHA-256 of bytes, as 64 lower-case hex digits (OpenSSL's EVP interface).
std::string sha256Hex(const std::string& bytes);
std::string sha256Hex(const uint8_t* data, size_t size);
// The SHA-256 of a file's content; throws InputError naming the file when it cannot be read.
std::string sha256File(const std::string& path);

}  // namespace vilivo
