#include "sim/render/ground_cover.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vilivo::sim {

namespace {

// A plan box grown by a centimetre, so that a point on a triangle's edge is inside whatever the
// rounding of the cell arithmetic.
constexpr float kMargin = 0.01f;

Eigen::AlignedBox2f planBox(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  Eigen::AlignedBox2f box(a.head<2>());
  box.extend(b.head<2>());
  box.extend(c.head<2>());
  box.min().array() -= kMargin;
  box.max().array() += kMargin;
  return box;
}

}  // namespace

GroundCover::GroundCover(const Scene& scene, float clearance, const std::vector<size_t>& moving)
    : scene_(scene), clearance_(clearance), moving_(moving) {
  std::vector<uint8_t> moves(scene.meshes.size(), 0);
  for (size_t m : moving_)
    if (m < moves.size()) moves[m] = 1;
  std::vector<Eigen::AlignedBox2f> boxes;  // every static standing triangle's, edge-on ones too
  std::vector<int> tri_of_box;             // its index in tris_, or -1 when edge-on
  Eigen::AlignedBox2f all;
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    if (moves[m] || !standsOnGround(mesh.semantic_class)) continue;
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      Triangle tri;
      for (int k = 0; k < 3; ++k) tri.v[k] = mesh.positions[mesh.indices[t + k]];
      const Eigen::Vector2f e1 = (tri.v[1] - tri.v[0]).head<2>(), e2 = (tri.v[2] - tri.v[0]).head<2>();
      tri.area2 = e1.x() * e2.y() - e1.y() * e2.x();
      tri.cls = mesh.semantic_class;
      boxes.push_back(planBox(tri.v[0], tri.v[1], tri.v[2]));
      all.extend(boxes.back());
      if (std::abs(tri.area2) < 1e-9f) {
        tri_of_box.push_back(-1);
      } else {
        tri_of_box.push_back(static_cast<int>(tris_.size()));
        tris_.push_back(tri);
      }
    }
  }
  moving_boxes_.resize(moving_.size());
  update();
  if (boxes.empty()) return;
  lo_ = all.min();
  nx_ = std::max(1, static_cast<int>(std::ceil((all.max().x() - lo_.x()) / kCell)));
  ny_ = std::max(1, static_cast<int>(std::ceil((all.max().y() - lo_.y()) / kCell)));
  touched_.assign(static_cast<size_t>(nx_) * ny_, 0);
  const auto cells = [&](const Eigen::AlignedBox2f& b, auto&& visit) {
    const int x0 = std::clamp(static_cast<int>((b.min().x() - lo_.x()) / kCell), 0, nx_ - 1);
    const int x1 = std::clamp(static_cast<int>((b.max().x() - lo_.x()) / kCell), 0, nx_ - 1);
    const int y0 = std::clamp(static_cast<int>((b.min().y() - lo_.y()) / kCell), 0, ny_ - 1);
    const int y1 = std::clamp(static_cast<int>((b.max().y() - lo_.y()) / kCell), 0, ny_ - 1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) visit(static_cast<size_t>(y) * nx_ + x);
  };
  std::vector<uint32_t> count(touched_.size() + 1, 0);
  for (size_t i = 0; i < boxes.size(); ++i)
    cells(boxes[i], [&](size_t c) {
      touched_[c] = 1;
      count[c + 1] += tri_of_box[i] >= 0;
    });
  for (size_t c = 0; c + 1 < count.size(); ++c) count[c + 1] += count[c];
  first_ = count;
  tri_index_.resize(first_.back());
  for (size_t i = 0; i < boxes.size(); ++i)
    if (tri_of_box[i] >= 0) cells(boxes[i], [&](size_t c) { tri_index_[count[c]++] = static_cast<uint32_t>(tri_of_box[i]); });
}

void GroundCover::update() {
  for (size_t k = 0; k < moving_.size(); ++k) {
    Eigen::AlignedBox2f box;
    if (moving_[k] < scene_.meshes.size())
      for (const Eigen::Vector3f& p : scene_.meshes[moving_[k]].positions) box.extend(p.head<2>());
    if (!box.isEmpty()) {
      box.min().array() -= kMargin;
      box.max().array() += kMargin;
    }
    moving_boxes_[k] = box;
  }
}

int GroundCover::cellIndex(float x, float y) const {
  if (touched_.empty()) return -1;
  const float fx = (x - lo_.x()) / kCell, fy = (y - lo_.y()) / kCell;
  if (!(fx >= 0.0f && fy >= 0.0f && fx < nx_ && fy < ny_)) return -1;
  return static_cast<int>(fy) * nx_ + static_cast<int>(fx);
}

bool GroundCover::mayCover(float x, float y) const {
  for (const Eigen::AlignedBox2f& b : moving_boxes_)
    if (!b.isEmpty() && b.contains(Eigen::Vector2f(x, y))) return true;
  const int c = cellIndex(x, y);
  return c >= 0 && touched_[c];
}

std::optional<SemanticClass> GroundCover::above(const Eigen::Vector3f& p) const {
  const int c = cellIndex(p.x(), p.y());
  if (c < 0) return std::nullopt;
  float lowest = p.z() + clearance_;
  std::optional<SemanticClass> found;
  for (uint32_t k = first_[c]; k < first_[c + 1]; ++k) {
    const Triangle& t = tris_[tri_index_[k]];
    // Barycentric coordinates of p's column in the triangle's plan.
    const Eigen::Vector2f q = p.head<2>() - t.v[0].head<2>();
    const Eigen::Vector2f e1 = (t.v[1] - t.v[0]).head<2>(), e2 = (t.v[2] - t.v[0]).head<2>();
    const float b1 = (q.x() * e2.y() - q.y() * e2.x()) / t.area2;
    const float b2 = (e1.x() * q.y() - e1.y() * q.x()) / t.area2;
    if (b1 < 0.0f || b2 < 0.0f || b1 + b2 > 1.0f) continue;
    const float z = t.v[0].z() + b1 * (t.v[1].z() - t.v[0].z()) + b2 * (t.v[2].z() - t.v[0].z());
    if (z > p.z() + kLift && z < lowest) {
      lowest = z;
      found = t.cls;
    }
  }
  return found;
}

}  // namespace vilivo::sim
