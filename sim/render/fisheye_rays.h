// The primary rays of one camera, made once from its lens model.
//
// One ray per pixel through the pixel centre, along camera.unproject(pixel); pixels outside the
// lens's field of view have none. With each ray go its differentials, the change of the bearing
// per pixel step in x and y (the columns of unproject's Jacobian), from which the renderer finds
// each pixel's footprint on the surface it hits.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "vilivo/core/camera_model.h"

namespace vilivo::sim {

class CameraRays final {
 public:
  // The rays of a block of 4 x 4 pixels, lane (y % 4) * 4 + x % 4, each quantity an array of
  // 16 lanes (the renderer's packet layout): bearing, its changes per pixel step in x and y,
  // the angle off the optical axis (radians, for vignetting); lanes outside the lens's field of
  // view, or beyond the image, are not valid and hold zeros.
  struct Block {
    alignas(64) float bearing[3][16];
    alignas(64) float d_dx[3][16];
    alignas(64) float d_dy[3][16];
    alignas(64) float theta[16];
    bool valid[16];
  };

  explicit CameraRays(const CameraModel& camera);

  int width() const { return width_; }
  int height() const { return height_; }
  size_t validCount() const { return valid_count_; }

  // The block whose top-left pixel is (4 bx, 4 by).
  const Block& block(int bx, int by) const { return blocks_[static_cast<size_t>(by) * blocks_x_ + bx]; }

  bool valid(int x, int y) const { return at(x, y).valid[lane(x, y)]; }
  Eigen::Vector3f bearing(int x, int y) const { return column(at(x, y).bearing, lane(x, y)); }
  Eigen::Vector3f dBearingDx(int x, int y) const { return column(at(x, y).d_dx, lane(x, y)); }
  Eigen::Vector3f dBearingDy(int x, int y) const { return column(at(x, y).d_dy, lane(x, y)); }
  float theta(int x, int y) const { return at(x, y).theta[lane(x, y)]; }

 private:
  const Block& at(int x, int y) const { return block(x / 4, y / 4); }
  static int lane(int x, int y) { return (y % 4) * 4 + x % 4; }
  static Eigen::Vector3f column(const float v[3][16], int i) { return {v[0][i], v[1][i], v[2][i]}; }

  int width_, height_, blocks_x_;
  size_t valid_count_ = 0;
  std::vector<Block> blocks_;
};

}  // namespace vilivo::sim
