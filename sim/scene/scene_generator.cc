#include "sim/scene/scene_generator.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "sim/scene/actor_models.h"
#include "vilivo/core/counter_rng.h"
#include "vilivo/core/error.h"

namespace vilivo::sim {

namespace {

using Eigen::Vector2f;
using Eigen::Vector3f;

// Purposes: the `frame` field of the generator's keys, so that one texture's draws never shift
// another's.
enum Purpose : uint64_t {
  kGroundNoise = 1,
  kGroundStones,
  kGroundStains,
  kGroundCracks,
  kTyreMarks,
  kLeaves,
  kFacade,
  kLayout,
  kCars,
  kTrees,
  kPaint,
  kPavers,
};

class Random {
 public:
  Random(uint64_t seed, uint64_t purpose, uint64_t index = 0)
      : rng_(seed, RandomStream::kSceneGeneration, purpose, index) {}
  double uniform(double a = 0.0, double b = 1.0) { return a + (b - a) * rng_.uniform(); }
  int integer(int n) { return std::min(n - 1, static_cast<int>(rng_.uniform() * n)); }
  double normal() { return rng_.normal(); }

 private:
  CounterRng rng_;
};

// White noise in [0, 1), one keyed draw a pixel.
cv::Mat whiteNoise(int size, uint64_t seed, uint64_t purpose, uint64_t variant) {
  cv::Mat m(size, size, CV_32F);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      CounterRng r(seed, RandomStream::kSceneGeneration, purpose, variant, static_cast<uint64_t>(y) * size + x);
      m.at<float>(y, x) = static_cast<float>(r.uniform());
    }
  return m;
}

// Tileable value noise in about [-1, 1]: a random cells x cells grid, cubic-interpolated with
// wrap-around.
cv::Mat valueNoise(int size, int cells, uint64_t seed, uint64_t purpose, uint64_t variant) {
  cv::Mat g = whiteNoise(cells, seed, purpose, variant * 131 + cells) * 2.0 - 1.0;
  cv::Mat padded;
  cv::copyMakeBorder(g, padded, 2, 2, 2, 2, cv::BORDER_WRAP);
  const int step = size / cells;
  cv::Mat up;
  cv::resize(padded, up, cv::Size((cells + 4) * step, (cells + 4) * step), 0, 0, cv::INTER_CUBIC);
  const int off = 2 * step + step / 2;
  cv::Mat out = up(cv::Rect(off - step / 2, off - step / 2, size, size)).clone();
  return out;
}

// Gaussian blur with wrap-around, so that the texture tiles.
cv::Mat blurWrap(const cv::Mat& m, double sigma) {
  const int pad = static_cast<int>(std::ceil(3 * sigma)) + 1;
  cv::Mat padded, blurred;
  cv::copyMakeBorder(m, padded, pad, pad, pad, pad, cv::BORDER_WRAP);
  cv::GaussianBlur(padded, blurred, cv::Size(0, 0), sigma);
  return blurred(cv::Rect(pad, pad, m.cols, m.rows)).clone();
}

cv::Mat toU8(const cv::Mat& f) {
  cv::Mat u;
  f.convertTo(u, CV_8U);
  return u;
}

// Soft elliptical blobs multiplied into the image (stains < 1, wear > 1), kept off the edges.
void blobs(cv::Mat* img, int count, double rmin, double rmax, double fmin, double fmax, Random* r) {
  const int s = img->cols;
  for (int i = 0; i < count; ++i) {
    cv::Mat mask = cv::Mat::zeros(s, s, CV_32F);
    const double rx = r->uniform(rmin, rmax) * s, ry = rx * r->uniform(0.4, 1.0);
    const cv::Point c(static_cast<int>(r->uniform(rx + 4, s - rx - 4)), static_cast<int>(r->uniform(rx + 4, s - rx - 4)));
    cv::ellipse(mask, c, cv::Size(static_cast<int>(rx), static_cast<int>(ry)), r->uniform(0, 180), 0, 360, 1.0, -1, cv::LINE_AA);
    cv::GaussianBlur(mask, mask, cv::Size(0, 0), rx * 0.35 + 1);
    const double f = r->uniform(fmin, fmax);
    *img = img->mul(1.0 + (f - 1.0) * mask);
  }
}

// Asphalt: mid grey with fine aggregate (sharp light and dark stones of 1-4 px), mottling, wear
// and oil stains.
cv::Mat asphaltTexture(int size, uint64_t seed, int variant) {
  Random r(seed, kGroundStones, variant);
  cv::Mat f = cv::Mat(size, size, CV_32F, cv::Scalar(82.0));
  f += valueNoise(size, 8, seed, kGroundNoise, variant) * 9.0;
  f += valueNoise(size, 32, seed, kGroundNoise, variant) * 6.0;
  cv::Mat grain = whiteNoise(size, seed, kGroundNoise, 100 + variant);
  f += (blurWrap(grain, 0.8) - 0.5) * 70.0;
  const int stones = size * size / 90;
  for (int i = 0; i < stones; ++i) {
    const cv::Point c(r.integer(size), r.integer(size));
    const int rad = 1 + r.integer(3);
    const double v = r.uniform() < 0.6 ? r.uniform(120, 175) : r.uniform(35, 60);
    if (c.x < rad + 1 || c.y < rad + 1 || c.x >= size - rad - 1 || c.y >= size - rad - 1) continue;
    cv::circle(f, c, rad, v, -1, cv::LINE_AA);
  }
  Random st(seed, kGroundStains, variant);
  blobs(&f, 1 + variant % 3, 0.05, 0.18, 0.55, 0.8, &st);  // oil stains
  blobs(&f, 1, 0.1, 0.25, 1.1, 1.2, &st);                   // wear
  cv::Mat u = toU8(f);
  cv::Mat bgr;
  cv::cvtColor(u, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

// Concrete: lighter, smoother, with pores, cracks, stains and tyre marks.
cv::Mat concreteTexture(int size, uint64_t seed, int variant) {
  Random r(seed, kGroundCracks, variant);
  cv::Mat f = cv::Mat(size, size, CV_32F, cv::Scalar(150.0));
  f += valueNoise(size, 4, seed, kGroundNoise, 10 + variant) * 14.0;
  f += valueNoise(size, 16, seed, kGroundNoise, 10 + variant) * 8.0;
  f += (blurWrap(whiteNoise(size, seed, kGroundNoise, 200 + variant), 0.7) - 0.5) * 40.0;
  for (int i = 0; i < size * size / 400; ++i) {  // pores
    const cv::Point c(r.integer(size - 4) + 2, r.integer(size - 4) + 2);
    cv::circle(f, c, 1, r.uniform(70, 110), -1, cv::LINE_AA);
  }
  const int cracks = 1 + variant % 2;
  for (int k = 0; k < cracks; ++k) {  // random-walk cracks
    cv::Point2d p(r.uniform(0.2, 0.8) * size, r.uniform(0.2, 0.8) * size);
    double dir = r.uniform(0, 2 * M_PI);
    const int steps = size / 3;
    for (int i = 0; i < steps; ++i) {
      dir += r.normal() * 0.35;
      const cv::Point2d q = p + cv::Point2d(std::cos(dir), std::sin(dir)) * 3.0;
      if (q.x < 2 || q.y < 2 || q.x > size - 3 || q.y > size - 3) break;
      cv::line(f, p, q, 85.0, 1, cv::LINE_AA);
      p = q;
    }
  }
  Random tm(seed, kTyreMarks, variant);
  if (variant % 2 == 0) {  // tyre marks: two dark curved bands
    const double y0 = tm.uniform(0.3, 0.5) * size, bend = tm.uniform(-0.2, 0.2) * size;
    for (int w = 0; w < 2; ++w) {
      cv::Mat mark = cv::Mat::zeros(size, size, CV_32F);
      std::vector<cv::Point> pts;
      for (int x = 0; x <= size; x += 8) {
        const double u = static_cast<double>(x) / size;
        pts.emplace_back(x, static_cast<int>(y0 + w * 0.3 * size + bend * 4 * u * (1 - u)));
      }
      cv::polylines(mark, pts, false, 1.0, std::max(3, size / 40), cv::LINE_AA);
      cv::GaussianBlur(mark, mark, cv::Size(0, 0), 2.0);
      mark = mark.mul(valueNoise(size, 16, seed, kTyreMarks, variant * 2 + w) * 0.3 + 0.7);
      f = f.mul(1.0 - 0.25 * mark);
    }
  }
  Random st(seed, kGroundStains, 10 + variant);
  blobs(&f, 1 + variant % 2, 0.05, 0.15, 0.65, 0.85, &st);
  cv::Mat u = toU8(f);
  cv::Mat bgr;
  cv::cvtColor(u, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

// Paving stones for the open plaza: rectangular pavers in a running bond, each its own shade,
// with dark joints and grain: texture everywhere.
cv::Mat paverTexture(int size, uint64_t seed, int variant) {
  Random r(seed, kPavers, variant);
  cv::Mat f(size, size, CV_32FC3, cv::Scalar(60, 60, 60));
  const int rows = 8, cols = 4;
  const int h = size / rows, w = size / cols;
  for (int y = 0; y < rows; ++y)
    for (int x = -1; x < cols; ++x) {
      const int x0 = x * w + (y % 2) * w / 2;
      const double shade = r.uniform(0.75, 1.15);
      const cv::Scalar c(120 * shade, 128 * shade * r.uniform(0.95, 1.05), 140 * shade);
      cv::rectangle(f, cv::Rect(x0 + 2, y * h + 2, w - 4, h - 4), c, -1);
      if (x0 + w > size) cv::rectangle(f, cv::Rect(x0 - size + 2, y * h + 2, w - 4, h - 4), c, -1);
    }
  cv::Mat grain = blurWrap(whiteNoise(size, seed, kPavers, 50 + variant), 0.8) - 0.5;
  std::vector<cv::Mat> ch;
  cv::split(f, ch);
  for (auto& c : ch) c += grain * 60.0 + valueNoise(size, 16, seed, kPavers, 60 + variant) * 10.0;
  cv::merge(ch, f);
  cv::Mat u;
  f.convertTo(u, CV_8UC3);
  return u;
}

// Bare epoxy floor: one grey with a barely visible grain (feature-poor on purpose).
cv::Mat epoxyTexture(int size, uint64_t seed) {
  cv::Mat f = cv::Mat(size, size, CV_32F, cv::Scalar(128.0));
  f += valueNoise(size, 4, seed, kGroundNoise, 300) * 1.5;
  cv::Mat bgr;
  cv::cvtColor(toU8(f), bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

cv::Mat leafTexture(int size, uint64_t seed, int variant) {
  cv::Mat n = blurWrap(whiteNoise(size, seed, kLeaves, variant), 1.2);
  cv::Mat m = valueNoise(size, 8, seed, kLeaves, variant);
  std::vector<cv::Mat> ch(3);
  ch[0] = (n * 60 + m * 10 + 15);
  ch[1] = (n * 120 + m * 20 + 50);
  ch[2] = (n * 60 + m * 10 + 20);
  cv::Mat f, u;
  cv::merge(ch, f);
  f.convertTo(u, CV_8UC3);
  return u;
}

// A facade: plaster with two storeys of windows (BGR).
cv::Mat facadeTexture(int size, uint64_t seed, int variant) {
  Random r(seed, kFacade, variant);
  const cv::Scalar wall(r.uniform(140, 200), r.uniform(150, 200), r.uniform(160, 210));
  cv::Mat f(size, size, CV_8UC3, wall);
  cv::Mat grain = toU8(whiteNoise(size, seed, kFacade, 10 + variant) * 30.0);
  cv::Mat g3;
  cv::cvtColor(grain, g3, cv::COLOR_GRAY2BGR);
  f -= g3;
  const int n = 3, cell = size / n;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < n; ++x) {
      const cv::Rect w(x * cell + cell / 5, y * size / 2 + size / 10, cell * 3 / 5, size / 4);
      cv::rectangle(f, w, cv::Scalar(70, 55, 45) * r.uniform(0.7, 1.3), -1);
      cv::rectangle(f, w, cv::Scalar(230, 230, 230), 3);
      cv::line(f, {w.x + w.width / 2, w.y}, {w.x + w.width / 2, w.y + w.height}, cv::Scalar(230, 230, 230), 2);
    }
  return f;
}

// Worn white paint.
cv::Mat paintTexture(int size, uint64_t seed) {
  cv::Mat n = blurWrap(whiteNoise(size, seed, kPaint, 0), 0.7);
  cv::Mat f = 235.0 - n * 35.0;
  cv::Mat bgr;
  cv::cvtColor(toU8(f), bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

// Digits 0-9 in white on a dark plate, one 64 x 64 cell each.
cv::Mat digitAtlas() {
  cv::Mat f(64, 640, CV_8UC3, cv::Scalar(50, 50, 50));
  for (int d = 0; d < 10; ++d)
    cv::putText(f, std::to_string(d), {d * 64 + 12, 52}, cv::FONT_HERSHEY_DUPLEX, 1.8, cv::Scalar(240, 240, 240), 3,
                cv::LINE_AA);
  return f;
}

class Generator {
 public:
  Generator(const std::string& name, uint64_t seed, const GeneratorOptions& o) : b_(name), seed_(seed), opt_(o) {}

  SceneBuilder& builder() { return b_; }
  uint64_t seed() const { return seed_; }
  int size() const { return std::clamp(opt_.texture_size, 64, 1024); }

  int material(const std::string& name, const Vector3f& colour, int texture = -1,
               const Vector3f& emissive = Vector3f::Zero()) {
    auto it = materials_.find(name);
    if (it != materials_.end()) return it->second;
    const int m = b_.addMaterial(name, colour, texture, emissive);
    materials_[name] = m;
    return m;
  }
  int texture(const std::string& name, const cv::Mat& img) { return b_.addTexture(name, img); }

  // Ground tiles of `tile` metres, each one of the texture variants, rotated by multiples of 90
  // degrees so that the pattern does not repeat.
  void groundTiles(const std::string& name, Vector2f lo, Vector2f hi, float tile, const std::vector<int>& mats,
                   SemanticClass c) {
    uint64_t h = 1469598103934665603ULL;  // FNV-1a: the same on every platform
    for (char ch : name) h = (h ^ static_cast<unsigned char>(ch)) * 1099511628211ULL;
    Random r(seed_, kLayout, h & 0xffff);
    const int nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / tile - 1e-4f));
    const int ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / tile - 1e-4f));
    // One mesh per material, tiles as quads with rotated uvs.
    std::vector<std::vector<Vector3f>> P(mats.size());
    std::vector<std::vector<Vector2f>> UV(mats.size());
    std::vector<std::vector<uint32_t>> I(mats.size());
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int v = r.integer(static_cast<int>(mats.size()));
        const int rot = r.integer(4);
        const float x0 = lo.x() + i * tile, y0 = lo.y() + j * tile;
        const float x1 = std::min(hi.x(), x0 + tile), y1 = std::min(hi.y(), y0 + tile);
        const float fu = (x1 - x0) / tile, fv = (y1 - y0) / tile;
        Vector2f uv[4] = {{0, fv}, {fu, fv}, {fu, 0}, {0, 0}};  // corners (x0,y0) (x1,y0) (x1,y1) (x0,y1)
        const auto base = static_cast<uint32_t>(P[v].size());
        const Vector3f corners[4] = {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}};
        for (int k = 0; k < 4; ++k) {
          P[v].push_back(corners[k]);
          Vector2f t = uv[k];
          for (int q = 0; q < rot; ++q) t = Vector2f(1.0f - t.y(), t.x());
          UV[v].push_back(t);
        }
        for (uint32_t q : {0u, 1u, 2u, 0u, 2u, 3u}) I[v].push_back(base + q);
      }
    for (size_t v = 0; v < mats.size(); ++v) {
      if (P[v].empty()) continue;
      std::vector<Vector3f> N(P[v].size(), Vector3f(0, 0, 1));
      b_.addMesh(name + "_" + std::to_string(v), c, P[v], N, UV[v], I[v], mats[v]);
    }
  }

  // A painted stripe from a to b (ground plane), `width` metres wide.
  void stripe(const std::string& name, Vector2f a, Vector2f b, float width, int mat) {
    const Vector2f d = (b - a).normalized();
    const Vector2f n(-d.y(), d.x());
    const float z = 0.004f;
    auto P = [&](Vector2f p) { return Vector3f(p.x(), p.y(), z); };
    b_.addQuad(name, P(a - n * width / 2), P(b - n * width / 2), P(b + n * width / 2), P(a + n * width / 2),
               SemanticClass::kLaneMarking, mat, 0.5f);
  }

  // A painted arrow pointing along `dir` (radians) centred at c.
  void arrow(const std::string& name, Vector2f c, float dir, int mat) {
    const float L = 2.4f, W = 0.25f, H = 0.8f, HW = 0.45f;
    std::vector<Vector2f> local = {{-L / 2, -W / 2}, {L / 2 - H, -W / 2}, {L / 2 - H, W / 2}, {-L / 2, W / 2},
                                   {L / 2 - H, -HW}, {L / 2, 0}, {L / 2 - H, HW}};
    std::vector<Vector3f> P;
    const float cs = std::cos(dir), sn = std::sin(dir);
    for (const auto& p : local) P.emplace_back(c.x() + cs * p.x() - sn * p.y(), c.y() + sn * p.x() + cs * p.y(), 0.004f);
    std::vector<Vector3f> N(P.size(), Vector3f(0, 0, 1));
    std::vector<Vector2f> UV;
    for (const auto& p : local) UV.emplace_back(p.x() / 0.5f, p.y() / 0.5f);
    b_.addMesh(name, SemanticClass::kLaneMarking, P, N, UV, {0, 1, 2, 0, 2, 3, 4, 5, 6}, mat);
  }

  // A parked car (actor_models.h's procedural car: a body type, its size and paint from the
  // seed), centred at c and heading along yaw; the cars of a scene share their materials.
  void car(const std::string& name, Vector2f c, float yaw, int index) {
    CounterRng r(seed_, RandomStream::kSceneGeneration, kCars, static_cast<uint64_t>(index));
    double u[7];
    for (double& x : u) x = r.uniform();
    const CarShape shape = carShapeFromUniforms(u);
    const Scene model = proceduralCar(shape, name);
    // The model's origin is its rear axle: its middle (bumpers included) goes to c.
    const float mid = 0.5f * shape.length - shape.rear_overhang;
    const Eigen::Affine3f T = Eigen::Translation3f(c.x(), c.y(), 0.0f) * Eigen::AngleAxisf(yaw, Vector3f::UnitZ()) *
                              Eigen::Translation3f(-mid, 0.0f, 0.0f);
    for (const Mesh& m : model.meshes) {
      const Material& mm = model.materials[static_cast<size_t>(m.material)];
      const std::string key = mm.name == "paint" ? "car_paint_" + std::to_string(shape.paint) : "car_" + mm.name;
      auto it = materials_.find(key);
      if (it == materials_.end()) {
        Material shared = mm;
        shared.name = key;
        it = materials_.emplace(key, b_.addMaterial(shared)).first;
      }
      b_.addMesh(name + "_" + m.name.substr(0, m.name.find('/')), m.semantic_class, m.positions, m.normals, m.uvs, m.indices, it->second, T);
    }
  }

  // An icosphere of radius r (subdivided twice: 320 triangles).
  void sphere(const std::string& name, const Vector3f& c, float rad, SemanticClass cls, int mat) {
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<Vector3f> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                               {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    std::vector<uint32_t> f = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6,
                               7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7,
                               9, 8, 1};
    for (auto& p : v) p.normalize();
    for (int level = 0; level < 2; ++level) {
      std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
      auto midpoint = [&](uint32_t a, uint32_t b) {
        const auto key = std::minmax(a, b);
        auto it = mid.find(key);
        if (it != mid.end()) return it->second;
        v.push_back((v[a] + v[b]).normalized());
        return mid[key] = static_cast<uint32_t>(v.size() - 1);
      };
      std::vector<uint32_t> g;
      for (size_t i = 0; i < f.size(); i += 3) {
        const uint32_t a = midpoint(f[i], f[i + 1]), b = midpoint(f[i + 1], f[i + 2]), cc = midpoint(f[i + 2], f[i]);
        for (uint32_t q : {f[i], a, cc, f[i + 1], b, a, f[i + 2], cc, b, a, b, cc}) g.push_back(q);
      }
      f = g;
    }
    std::vector<Vector3f> P, N;
    std::vector<Vector2f> UV;
    for (const auto& p : v) {
      N.push_back(p);
      P.push_back(c + p * rad);
      UV.emplace_back(std::atan2(p.y(), p.x()) * rad / 1.5f, p.z() * rad / 1.5f);
    }
    b_.addMesh(name, cls, P, N, UV, f, mat);
  }

  void tree(const std::string& name, Vector2f c, int index, int leaves) {
    Random r(seed_, kTrees, index);
    const float h = static_cast<float>(r.uniform(2.2, 3.2)), rad = static_cast<float>(r.uniform(1.3, 2.0));
    b_.addBox(name + "_trunk", {c.x(), c.y(), h / 2}, {0.3f, 0.3f, h}, 0.0f, SemanticClass::kVegetation,
              material("bark", {0.25f, 0.18f, 0.12f}));
    sphere(name + "_crown", {c.x(), c.y(), h + rad * 0.8f}, rad, SemanticClass::kVegetation, leaves);
  }

  void pole(const std::string& name, Vector2f c) {
    const int metal = material("pole_metal", {0.35f, 0.36f, 0.38f});
    b_.addBox(name, {c.x(), c.y(), 3.0f}, {0.16f, 0.16f, 6.0f}, 0.0f, SemanticClass::kOtherObstacle, metal);
    b_.addBox(name + "_head", {c.x() + 0.4f, c.y(), 6.0f}, {0.9f, 0.3f, 0.12f}, 0.0f, SemanticClass::kOtherObstacle, metal);
  }

  // Bay number: a dark plate with white digits, on the ground at c, reading along `dir`.
  void bayNumber(const std::string& name, Vector2f c, float dir, int number, int atlas_mat) {
    const std::string s = std::to_string(number);
    const float cw = 0.35f, ch = 0.45f;
    const float total = cw * s.size();
    std::vector<Vector3f> P, N;
    std::vector<Vector2f> UV;
    std::vector<uint32_t> I;
    const float cs = std::cos(dir), sn = std::sin(dir);
    auto W = [&](float x, float y) { return Vector3f(c.x() + cs * x - sn * y, c.y() + sn * x + cs * y, 0.005f); };
    for (size_t k = 0; k < s.size(); ++k) {
      const int d = s[k] - '0';
      const float x0 = -total / 2 + k * cw, x1 = x0 + cw;
      const auto base = static_cast<uint32_t>(P.size());
      // Reading direction x along `dir`, text up along +y of that frame.
      P.push_back(W(x0, -ch / 2));
      P.push_back(W(x1, -ch / 2));
      P.push_back(W(x1, ch / 2));
      P.push_back(W(x0, ch / 2));
      UV.emplace_back(d / 10.0f, 1.0f);
      UV.emplace_back((d + 1) / 10.0f, 1.0f);
      UV.emplace_back((d + 1) / 10.0f, 0.0f);
      UV.emplace_back(d / 10.0f, 0.0f);
      for (int q = 0; q < 4; ++q) N.emplace_back(0, 0, 1);
      for (uint32_t q : {0u, 1u, 2u, 0u, 2u, 3u}) I.push_back(base + q);
    }
    b_.addMesh(name, SemanticClass::kLaneMarking, P, N, UV, I, atlas_mat);
  }

 private:
  SceneBuilder b_;
  uint64_t seed_;
  GeneratorOptions opt_;
  std::map<std::string, int> materials_;
};

// A row of bays: `count` bays of 2.5 m along x from x0, between y = y_entry and y_back (the entry
// faces the aisle). Lines at the bay boundaries; cars parked nose-in or reversed in; `empty`
// bays and a share of random ones stay free.
void bayRow(Generator& g, const std::string& name, float x0, int count, float y_entry, float y_back, int paint,
            const std::set<int>& keep_empty, double occupancy, int* car_index, int number_base, int atlas) {
  Random r(g.seed(), kLayout, 1000 + static_cast<uint64_t>(number_base));
  const float dir = y_back > y_entry ? 1.0f : -1.0f;
  for (int k = 0; k <= count; ++k) {
    const float x = x0 + 2.5f * k;
    g.stripe(name + "_line" + std::to_string(k), {x, y_entry}, {x, y_back - dir * 0.3f}, 0.12f, paint);
  }
  for (int k = 0; k < count; ++k) {
    const float xc = x0 + 2.5f * (k + 0.5f);
    if (atlas >= 0)
      g.bayNumber(name + "_no" + std::to_string(k), {xc, y_back - dir * 0.7f}, dir > 0 ? 0.0f : float(M_PI),
                  number_base + k, atlas);
    const bool take = !keep_empty.count(k) && r.uniform() < occupancy;
    if (!take) continue;
    const float depth = std::abs(y_back - y_entry);
    const float yc = 0.5f * (y_entry + y_back) + dir * static_cast<float>(r.uniform(-0.1, 0.15));
    const float yaw = (r.uniform() < 0.5 ? 1.0f : -1.0f) * static_cast<float>(M_PI / 2) +
                      static_cast<float>(r.uniform(-0.03, 0.03));
    (void)depth;
    g.car(name + "_car" + std::to_string(k), {xc + static_cast<float>(r.uniform(-0.12, 0.12)), yc}, yaw, (*car_index)++);
  }
}

void lights(Generator& g, bool outdoor) {
  if (outdoor) {
    g.builder().addSun(Vector3f(0.45f, -0.35f, 0.82f).normalized(), {3.0f, 2.9f, 2.7f});
    g.builder().setSky({0.25f, 0.35f, 0.6f}, {0.6f, 0.65f, 0.75f}, Vector3f::Zero());
  } else {
    g.builder().setSky(Vector3f::Zero(), Vector3f::Zero(), {0.35f, 0.35f, 0.33f});
  }
}

SceneBuilder outdoor(uint64_t seed, const GeneratorOptions& o) {
  Generator g("outdoor-lot", seed, o);
  const int S = g.size();
  std::vector<int> asphalt;
  for (int v = 0; v < 4; ++v)
    asphalt.push_back(g.material("asphalt_" + std::to_string(v), Vector3f::Ones(),
                                 g.texture("asphalt_" + std::to_string(v), asphaltTexture(S, seed, v))));
  const int paint_tex = g.texture("paint", paintTexture(128, seed));
  const int white = g.material("paint_white", {0.9f, 0.9f, 0.9f}, paint_tex);
  const int yellow = g.material("paint_yellow", {0.95f, 0.75f, 0.15f}, paint_tex);
  const int kerb_tex = g.texture("kerb", concreteTexture(256, seed, 5));
  const int kerb = g.material("kerb", {0.85f, 0.85f, 0.85f}, kerb_tex);
  const int leaves = g.material("leaves", Vector3f::Ones(), g.texture("leaves", leafTexture(256, seed, 0)));
  const int grass = g.material("grass", {0.6f, 0.8f, 0.5f}, g.texture("grass", leafTexture(256, seed, 1)));
  std::vector<int> facade;
  for (int v = 0; v < 3; ++v)
    facade.push_back(g.material("facade_" + std::to_string(v), Vector3f::Ones(),
                                g.texture("facade_" + std::to_string(v), facadeTexture(256, seed, v))));

  g.groundTiles("asphalt", {-40, -28}, {40, 28}, 3.0f, asphalt, SemanticClass::kDrivableGround);
  int car_index = 0;
  // Rows: north and south of A (y = 0), south of B (y = 19), north of C (y = -19).
  bayRow(g, "rowA_n", -30, 24, 3.5f, 8.5f, white, {9, 10, 11}, 0.7, &car_index, 100, -1);
  bayRow(g, "rowA_s", -30, 24, -3.5f, -8.5f, white, {}, 0.7, &car_index, 200, -1);
  bayRow(g, "rowB_s", -30, 24, 15.5f, 10.5f, white, {}, 0.65, &car_index, 300, -1);
  bayRow(g, "rowC_n", -30, 24, -15.5f, -10.5f, white, {}, 0.65, &car_index, 400, -1);
  // Islands between back-to-back rows: curb, grass, hedge, trees and light poles.
  for (int side : {+1, -1}) {
    const float y0 = side > 0 ? 8.5f : -10.5f, y1 = y0 + 2.0f;
    const std::string n = side > 0 ? "island_n" : "island_s";
    g.builder().addBox(n + "_curb", {0, 0.5f * (y0 + y1), 0.075f}, {60.0f, 2.0f, 0.15f}, 0.0f, SemanticClass::kCurb, kerb, 0.5f);
    g.builder().addGroundQuad(n + "_grass", {-29.8f, y0 + 0.2f}, {29.8f, y1 - 0.2f}, 0.151f, SemanticClass::kVegetation, grass, 1.0f);
    g.builder().addBox(n + "_hedge_w", {-18, 0.5f * (y0 + y1), 0.65f}, {18.0f, 0.9f, 1.0f}, 0.0f, SemanticClass::kVegetation, leaves, 0.8f);
    g.builder().addBox(n + "_hedge_e", {18, 0.5f * (y0 + y1), 0.65f}, {18.0f, 0.9f, 1.0f}, 0.0f, SemanticClass::kVegetation, leaves, 0.8f);
    for (int k = 0; k < 3; ++k)
      g.tree(n + "_tree" + std::to_string(k), {-5.0f + 5.0f * k, 0.5f * (y0 + y1)}, (side > 0 ? 0 : 10) + k, leaves);
    g.pole(n + "_pole_w", {-25.0f, 0.5f * (y0 + y1)});
    g.pole(n + "_pole_e", {25.0f, 0.5f * (y0 + y1)});
  }
  // Aisle markings: centre dashes and arrows.
  for (float y : {0.0f, 19.0f, -19.0f}) {
    for (float x = -28; x < 28; x += 6)
      g.stripe("dash_" + std::to_string(int(y)) + "_" + std::to_string(int(x + 100)), {x, y}, {x + 3, y}, 0.12f, yellow);
    g.arrow("arrow_" + std::to_string(int(y)) + "_e", {-12, y - 1.8f}, 0.0f, white);
    g.arrow("arrow_" + std::to_string(int(y)) + "_w", {12, y + 1.8f}, float(M_PI), white);
  }
  // Edge curbs, with a pedestrian strip and facades beyond.
  g.builder().addBox("curb_n", {0, 22.9f, 0.075f}, {80.0f, 0.8f, 0.15f}, 0.0f, SemanticClass::kCurb, kerb, 0.5f);
  g.builder().addBox("curb_s", {0, -22.9f, 0.075f}, {80.0f, 0.8f, 0.15f}, 0.0f, SemanticClass::kCurb, kerb, 0.5f);
  g.builder().addBox("curb_e", {38.4f, 0, 0.075f}, {0.8f, 45.0f, 0.15f}, 0.0f, SemanticClass::kCurb, kerb, 0.5f);
  g.builder().addBox("curb_w", {-38.4f, 0, 0.075f}, {0.8f, 45.0f, 0.15f}, 0.0f, SemanticClass::kCurb, kerb, 0.5f);
  for (int k = 0; k < 6; ++k) {
    g.builder().addBox("facade_n" + std::to_string(k), {-33.3f + 13.3f * k, 32.0f, 5.0f}, {13.0f, 8.0f, 10.0f}, 0.0f,
                       SemanticClass::kWall, facade[k % 3], 6.0f);
    g.builder().addBox("facade_s" + std::to_string(k), {-33.3f + 13.3f * k, -32.0f, 4.0f}, {13.0f, 8.0f, 8.0f}, 0.0f,
                       SemanticClass::kWall, facade[(k + 1) % 3], 6.0f);
  }
  g.builder().addBox("facade_e", {46.0f, 0, 6.0f}, {8.0f, 56.0f, 12.0f}, 0.0f, SemanticClass::kWall, facade[2], 6.0f);
  g.builder().addBox("facade_w", {-46.0f, 0, 5.0f}, {8.0f, 56.0f, 10.0f}, 0.0f, SemanticClass::kWall, facade[0], 6.0f);
  for (int k = 0; k < 4; ++k) {
    g.tree("edge_tree_n" + std::to_string(k), {-30.0f + 20.0f * k, 25.5f}, 20 + k, leaves);
    g.tree("edge_tree_s" + std::to_string(k), {-30.0f + 20.0f * k, -25.5f}, 30 + k, leaves);
  }
  lights(g, true);
  return g.builder();
}

SceneBuilder indoor(uint64_t seed, const GeneratorOptions& o) {
  Generator g("indoor-garage", seed, o);
  const int S = g.size();
  std::vector<int> concrete;
  for (int v = 0; v < 4; ++v)
    concrete.push_back(g.material("concrete_" + std::to_string(v), Vector3f::Ones(),
                                  g.texture("concrete_" + std::to_string(v), concreteTexture(S, seed, v))));
  const int paint_tex = g.texture("paint", paintTexture(128, seed));
  const int white = g.material("paint_white", {0.9f, 0.9f, 0.9f}, paint_tex);
  const int yellow = g.material("paint_yellow", {0.95f, 0.75f, 0.15f}, paint_tex);
  const int atlas = g.material("bay_numbers", Vector3f::Ones(), g.texture("digits", digitAtlas()));
  const int wall_tex = g.texture("wall", concreteTexture(256, seed, 7));
  const int wall = g.material("wall", {0.9f, 0.9f, 0.88f}, wall_tex);
  const int pillar = g.material("pillar", {0.85f, 0.85f, 0.85f}, wall_tex);
  const int ceiling = g.material("ceiling", {0.6f, 0.6f, 0.6f}, wall_tex);
  const int lamp = g.material("lamp", {1, 1, 1}, -1, {8.0f, 8.0f, 7.5f});

  g.groundTiles("floor", {-28.25f, -20.25f}, {28.25f, 20.25f}, 3.0f, concrete, SemanticClass::kDrivableGround);
  int car_index = 0;
  bayRow(g, "rowA_n", -20, 16, 3.25f, 8.25f, white, {}, 0.75, &car_index, 100, atlas);
  bayRow(g, "rowA_s", -20, 16, -3.25f, -8.25f, white, {}, 0.75, &car_index, 200, atlas);
  bayRow(g, "rowB_s", -20, 16, 13.25f, 8.25f, white, {13, 14, 15}, 0.7, &car_index, 300, atlas);
  bayRow(g, "rowC_n", -20, 16, -13.25f, -8.25f, white, {}, 0.7, &car_index, 400, atlas);
  // Pillars between back-to-back rows at every third bay boundary, and along the walls.
  for (int side : {+1, -1})
    for (int j = 1; j <= 16; j += 3) {
      const float x = -20.0f + 2.5f * j;
      g.builder().addBox("pillar_" + std::string(side > 0 ? "n" : "s") + std::to_string(j), {x, side * 8.25f, 1.4f},
                         {0.6f, 0.6f, 2.8f}, 0.0f, SemanticClass::kPillar, pillar, 1.0f);
    }
  // Walls, ceiling, lamps.
  const float H = 2.8f;
  g.builder().addBox("wall_n", {0, 20.4f, H / 2}, {57.0f, 0.3f, H}, 0.0f, SemanticClass::kWall, wall, 2.0f);
  g.builder().addBox("wall_s", {0, -20.4f, H / 2}, {57.0f, 0.3f, H}, 0.0f, SemanticClass::kWall, wall, 2.0f);
  g.builder().addBox("wall_e", {28.4f, 0, H / 2}, {0.3f, 41.0f, H}, 0.0f, SemanticClass::kWall, wall, 2.0f);
  g.builder().addBox("wall_w", {-28.4f, 0, H / 2}, {0.3f, 41.0f, H}, 0.0f, SemanticClass::kWall, wall, 2.0f);
  g.builder().addQuad("ceiling", {-28.25f, -20.25f, H}, {-28.25f, 20.25f, H}, {28.25f, 20.25f, H}, {28.25f, -20.25f, H},
                      SemanticClass::kCeiling, ceiling, 2.0f);
  int lamp_index = 0;
  for (float y : {-16.5f, -8.25f, 0.0f, 8.25f, 16.5f})
    for (float x = -24.0f; x <= 24.01f; x += 8.0f) {
      const std::string n = "lamp_" + std::to_string(lamp_index++);
      g.builder().addBox(n, {x, y, H - 0.05f}, {1.2f, 0.15f, 0.06f}, 0.0f, SemanticClass::kCeiling, lamp, 1.0f);
      g.builder().addLamp({x, y, H - 0.12f}, {6.0f, 6.0f, 5.6f}, 14.0f);
    }
  // Aisle markings: centre lines and arrows; a yellow edge line along the walls.
  for (float y : {0.0f, 16.5f, -16.5f}) {
    for (float x = -19; x < 19; x += 5)
      g.stripe("dash_" + std::to_string(int(y)) + "_" + std::to_string(int(x + 100)), {x, y}, {x + 2.5f, y}, 0.12f, white);
    g.arrow("arrow_" + std::to_string(int(y)) + "_e", {-10, y - 1.6f}, 0.0f, white);
    g.arrow("arrow_" + std::to_string(int(y)) + "_w", {10, y + 1.6f}, float(M_PI), white);
  }
  g.stripe("edge_e", {27.7f, -19.7f}, {27.7f, 19.7f}, 0.15f, yellow);
  g.stripe("edge_w", {-27.7f, -19.7f}, {-27.7f, 19.7f}, 0.15f, yellow);
  lights(g, false);
  return g.builder();
}

SceneBuilder scanPoor(uint64_t seed, const GeneratorOptions& o) {
  Generator g("fig8-scan-poor", seed, o);
  const int S = g.size();
  std::vector<int> pavers;
  for (int v = 0; v < 3; ++v)
    pavers.push_back(g.material("pavers_" + std::to_string(v), Vector3f::Ones(),
                                g.texture("pavers_" + std::to_string(v), paverTexture(S, seed, v))));
  const int leaves = g.material("leaves", Vector3f::Ones(), g.texture("leaves", leafTexture(256, seed, 0)));
  const int facade = g.material("facade", Vector3f::Ones(), g.texture("facade", facadeTexture(256, seed, 0)));
  g.groundTiles("plaza", {-35, -35}, {35, 35}, 2.0f, pavers, SemanticClass::kDrivableGround);
  // Far from the path (y in [-1, 4], x in [-25, 25]): kiosks, trees, buildings.
  for (int k = 0; k < 4; ++k) {
    g.builder().addBox("kiosk_n" + std::to_string(k), {-22.0f + 15.0f * k, 14.0f, 1.4f}, {3.0f, 2.5f, 2.8f}, 0.0f,
                       SemanticClass::kOtherObstacle, facade, 3.0f);
    g.tree("tree_s" + std::to_string(k), {-20.0f + 14.0f * k, -12.0f}, k, leaves);
  }
  for (int k = 0; k < 5; ++k)
    g.builder().addBox("building_n" + std::to_string(k), {-28.0f + 14.0f * k, 40.0f, 6.0f}, {13.0f, 8.0f, 12.0f}, 0.0f,
                       SemanticClass::kWall, facade, 6.0f);
  lights(g, true);
  return g.builder();
}

SceneBuilder featurePoor(uint64_t seed, const GeneratorOptions& o) {
  Generator g("fig8-feature-poor", seed, o);
  const int floor = g.material("epoxy", {0.8f, 0.8f, 0.8f}, g.texture("epoxy", epoxyTexture(64, seed)));
  const int wall = g.material("wall_plain", {0.75f, 0.75f, 0.72f});
  const int ceiling = g.material("ceiling_plain", {0.5f, 0.5f, 0.5f});
  const int lamp = g.material("lamp", {1, 1, 1}, -1, {8.0f, 8.0f, 7.5f});
  g.builder().addGroundQuad("floor", {-32, -8}, {32, 8}, 0.0f, SemanticClass::kDrivableGround, floor, 4.0f);
  const float H = 2.8f;
  // A wall 3.5 m north of the corridor's centre line, cars parked along the south side.
  g.builder().addBox("wall_n", {0, 3.6f, H / 2}, {64.0f, 0.2f, H}, 0.0f, SemanticClass::kWall, wall, 2.0f);
  g.builder().addBox("wall_s", {0, -8.1f, H / 2}, {64.0f, 0.2f, H}, 0.0f, SemanticClass::kWall, wall, 2.0f);
  g.builder().addBox("wall_e", {32.1f, -2.25f, H / 2}, {0.2f, 12.0f, H}, 0.0f, SemanticClass::kWall, wall, 2.0f);
  g.builder().addBox("wall_w", {-32.1f, -2.25f, H / 2}, {0.2f, 12.0f, H}, 0.0f, SemanticClass::kWall, wall, 2.0f);
  g.builder().addQuad("ceiling", {-32, -8, H}, {-32, 3.5f, H}, {32, 3.5f, H}, {32, -8, H}, SemanticClass::kCeiling, ceiling, 2.0f);
  Random r(seed, kLayout, 77);
  int car_index = 0;
  for (int k = 0; k < 22; ++k) {
    if (r.uniform() < 0.15) continue;
    g.car("car_" + std::to_string(k), {-28.0f + 2.6f * k, -5.5f}, float(M_PI / 2) * (k % 2 ? 1 : -1), car_index++);
  }
  int lamp_index = 0;
  for (float x = -28; x <= 28.01f; x += 8) {
    const std::string n = "lamp_" + std::to_string(lamp_index++);
    g.builder().addBox(n, {x, -1.0f, H - 0.05f}, {1.2f, 0.15f, 0.06f}, 0.0f, SemanticClass::kCeiling, lamp, 1.0f);
    g.builder().addLamp({x, -1.0f, H - 0.12f}, {6.0f, 6.0f, 5.6f}, 14.0f);
  }
  lights(g, false);
  return g.builder();
}

}  // namespace

GeneratedSceneKind generatedSceneKindFromName(const std::string& name, const std::string& field) {
  if (name == "outdoor") return GeneratedSceneKind::kOutdoor;
  if (name == "indoor") return GeneratedSceneKind::kIndoor;
  if (name == "scan_poor" || name == "scan-poor") return GeneratedSceneKind::kScanPoor;
  if (name == "feature_poor" || name == "feature-poor") return GeneratedSceneKind::kFeaturePoor;
  throw InputError("", field, "outdoor, indoor, scan_poor or feature_poor", "'" + name + "'");
}

const char* generatedSceneKindName(GeneratedSceneKind kind) {
  switch (kind) {
    case GeneratedSceneKind::kOutdoor: return "outdoor";
    case GeneratedSceneKind::kIndoor: return "indoor";
    case GeneratedSceneKind::kScanPoor: return "scan_poor";
    case GeneratedSceneKind::kFeaturePoor: return "feature_poor";
  }
  return "?";
}

SceneBuilder generateScene(GeneratedSceneKind kind, uint64_t seed, const GeneratorOptions& options) {
  switch (kind) {
    case GeneratedSceneKind::kOutdoor: return outdoor(seed, options);
    case GeneratedSceneKind::kIndoor: return indoor(seed, options);
    case GeneratedSceneKind::kScanPoor: return scanPoor(seed, options);
    case GeneratedSceneKind::kFeaturePoor: return featurePoor(seed, options);
  }
  return outdoor(seed, options);
}

}  // namespace vilivo::sim
