#include "vilivo/dataset/dataset_files.h"

#include <openssl/evp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "vilivo/core/error.h"

namespace vilivo {

namespace {

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

std::vector<double> parseRow(const std::string& line, size_t columns, const std::string& where,
                             size_t line_no, const char* const* names) {
  std::vector<double> v;
  const char* p = line.c_str();
  for (size_t c = 0; c < columns; ++c) {
    char* end = nullptr;
    const double x = std::strtod(p, &end);
    const std::string at = where + ":" + std::to_string(line_no);
    if (end == p || !std::isfinite(x))
      throw InputError(at, names[c], "a finite number", "'" + line + "'");
    v.push_back(x);
    p = end;
    if (c + 1 < columns) {
      if (*p != ',') throw InputError(at, names[c], std::to_string(columns) + " comma-separated numbers", "'" + line + "'");
      ++p;
    } else if (*p != '\0') {
      throw InputError(at, names[c], std::to_string(columns) + " comma-separated numbers", "'" + line + "'");
    }
  }
  return v;
}

void checkHeader(const std::vector<std::string>& lines, const std::string& header, const std::string& where) {
  if (lines.empty() || lines[0] != header)
    throw InputError(where + ":1", "header", "'" + header + "'", lines.empty() ? "an empty file" : "'" + lines[0] + "'");
}

}  // namespace

std::string formatFramesCsv(const std::vector<double>& timestamps) {
  std::string out = "frame,timestamp\n";
  char buf[64];
  for (size_t i = 0; i < timestamps.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%zu,%.9f\n", i, timestamps[i]);
    out += buf;
  }
  return out;
}

std::vector<double> parseFramesCsv(const std::string& text, const std::string& where) {
  const auto lines = splitLines(text);
  checkHeader(lines, "frame,timestamp", where);
  static const char* const names[] = {"frame", "timestamp"};
  std::vector<double> t;
  for (size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const auto row = parseRow(lines[i], 2, where, i + 1, names);
    if (row[0] != static_cast<double>(t.size()))
      throw InputError(where + ":" + std::to_string(i + 1), "frame", "frame " + std::to_string(t.size()), "'" + lines[i] + "'");
    if (!t.empty() && !(row[1] > t.back()))
      throw InputError(where + ":" + std::to_string(i + 1), "timestamp", "increasing timestamps", "'" + lines[i] + "'");
    t.push_back(row[1]);
  }
  return t;
}

std::string formatOdometryCsv(const std::vector<CanSample>& samples) {
  std::string out = "timestamp,wheel_speed,steering_angle,yaw_rate\n";
  char buf[128];
  for (const CanSample& s : samples) {
    std::snprintf(buf, sizeof buf, "%.9f,%.9f,%.9f,%.9f\n", s.timestamp, s.wheel_speed, s.steering_angle, s.yaw_rate);
    out += buf;
  }
  return out;
}

std::vector<CanSample> parseOdometryCsv(const std::string& text, const std::string& where) {
  const auto lines = splitLines(text);
  checkHeader(lines, "timestamp,wheel_speed,steering_angle,yaw_rate", where);
  static const char* const names[] = {"timestamp", "wheel_speed", "steering_angle", "yaw_rate"};
  std::vector<CanSample> out;
  for (size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const auto r = parseRow(lines[i], 4, where, i + 1, names);
    if (!out.empty() && !(r[0] > out.back().timestamp))
      throw InputError(where + ":" + std::to_string(i + 1), "timestamp", "increasing timestamps", "'" + lines[i] + "'");
    // Physical limits: a parking vehicle's CAN, not a value that would overflow the odometry.
    static const double limits[] = {0.0, kMaxWheelSpeed, kMaxSteeringAngle, kMaxYawRate};
    static const char* const what[] = {"", "a wheel speed within +-100 m/s", "a steering angle within +-1.5 rad",
                                       "a yaw rate within +-10 rad/s"};
    for (int c = 1; c < 4; ++c)
      if (!(std::abs(r[c]) <= limits[c]))
        throw InputError(where + ":" + std::to_string(i + 1), names[c], what[c], "'" + lines[i] + "'");
    out.push_back({r[0], r[1], r[2], r[3]});
  }
  return out;
}

namespace {

std::string hex(const unsigned char* md, unsigned len) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned i = 0; i < len; ++i) {
    out += digits[md[i] >> 4];
    out += digits[md[i] & 15];
  }
  return out;
}

}  // namespace

std::string sha256Hex(const uint8_t* data, size_t size) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(data, size, md, &len, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("EVP_Digest(sha256) failed");
  return hex(md, len);
}

std::string sha256Hex(const std::string& bytes) {
  return sha256Hex(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

std::string sha256File(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "a readable file", std::strerror(errno));
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    if (in.gcount() > 0) EVP_DigestUpdate(ctx, buf.data(), static_cast<size_t>(in.gcount()));
  }
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_DigestFinal_ex(ctx, md, &len);
  EVP_MD_CTX_free(ctx);
  return hex(md, len);
}

}  // namespace vilivo
