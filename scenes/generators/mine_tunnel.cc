#include "scenes/generators/mine_tunnel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/config_reader.h"
#include "core/error.h"
#include "core/rng.h"
#include "core/threading.h"
#include "scenes/actors/vehicle.h"
#include "scenes/world/shapes.h"
#include "scenes/world/static_builder.h"

namespace tofir::scenes {
namespace {

using core::Mat3;
using core::Vec3;
using core::Vec3f;

// ---------------------------------------------------------------------------------------------
// Noise

// 2-D gradient (Perlin) noise: a pseudo-random unit gradient at every integer lattice point,
// chosen by hashing (key, i, j), blended with the quintic fade 6t^5 - 15t^4 + 10t^3.
class GradientNoise {
 public:
  explicit GradientNoise(uint64_t key = 0) : key_(key) {}

  double operator()(double x, double y) const {
    const double x0 = std::floor(x), y0 = std::floor(y);
    const int64_t i = static_cast<int64_t>(x0), j = static_cast<int64_t>(y0);
    const double fx = x - x0, fy = y - y0;
    const double n00 = Dot(i, j, fx, fy), n10 = Dot(i + 1, j, fx - 1, fy);
    const double n01 = Dot(i, j + 1, fx, fy - 1), n11 = Dot(i + 1, j + 1, fx - 1, fy - 1);
    const double u = Fade(fx), v = Fade(fy);
    const double a = n00 + u * (n10 - n00), b = n01 + u * (n11 - n01);
    return a + v * (b - a);
  }

 private:
  static double Fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
  double Dot(int64_t i, int64_t j, double dx, double dy) const {
    // 16 gradient directions, offset from the axes by half a step.
    static const std::array<std::array<double, 2>, 16> kGradients = [] {
      std::array<std::array<double, 2>, 16> g{};
      for (int k = 0; k < 16; ++k) {
        const double a = (k + 0.5) * core::kPi / 8;
        g[k] = {std::cos(a), std::sin(a)};
      }
      return g;
    }();
    const uint64_t h = core::Mix64(key_ ^ (static_cast<uint64_t>(i) * 0x9e3779b97f4a7c15ull) ^
                                   (static_cast<uint64_t>(j) * 0xd1b54a32d192ed03ull));
    const auto& g = kGradients[h & 15];
    return g[0] * dx + g[1] * dy;
  }
  uint64_t key_;
};

// RMS of GradientNoise over the plane, estimated once from 256 x 256 samples spread over about
// 9000 lattice cells (standard error < 1 %); the same constant for every key.
double GradientNoiseRms() {
  static const double rms = [] {
    const GradientNoise noise(0x5eed);
    double sum = 0;
    const int n = 256;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const double v = noise(0.37 * i + 0.123, 0.37 * j + 0.456);
        sum += v * v;
      }
    }
    return std::sqrt(sum / (n * n));
  }();
  return rms;
}

// Fractal (fBm) sum of gradient noise octaves, scaled to zero mean and unit RMS. Octaves whose
// wavelength is below `min_wavelength_m` (the grid's Nyquist limit) are left out, and the
// scaling accounts for that, so the RMS stays 1 at any resolution.
class FractalNoise {
 public:
  FractalNoise(uint64_t key, double wavelength_m, int octaves, double gain,
               double min_wavelength_m) {
    core::Rng rng(key);
    double variance = 0;
    double amplitude = 1, wavelength = wavelength_m;
    for (int k = 0; k < octaves; ++k) {
      Octave o;
      o.noise = GradientNoise(rng.NextU64());
      o.frequency = 1.0 / wavelength;
      o.amplitude = amplitude;
      o.offset_x = rng.Uniform(0, 1000);
      o.offset_y = rng.Uniform(0, 1000);
      if (wavelength >= min_wavelength_m || k == 0) {
        octaves_.push_back(o);
        variance += amplitude * amplitude;
      }
      amplitude *= gain;
      wavelength *= 0.5;
    }
    const double scale = 1.0 / (std::sqrt(variance) * GradientNoiseRms());
    for (Octave& o : octaves_) o.amplitude *= scale;
  }

  double operator()(double x, double y) const {
    double sum = 0;
    for (const Octave& o : octaves_) {
      sum += o.amplitude * o.noise(x * o.frequency + o.offset_x, y * o.frequency + o.offset_y);
    }
    return sum;
  }

 private:
  struct Octave {
    GradientNoise noise;
    double frequency = 1, amplitude = 1, offset_x = 0, offset_y = 0;
  };
  std::vector<Octave> octaves_;
};

double SmoothStep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// RNG sub-streams of core::Stream::kWorld, one per feature, so adding draws to one feature
// never changes another.
enum Sub : uint64_t {
  kSubRockNoise = 1,
  kSubFloorNoise,
  kSubEndNoise,
  kSubPuddles,
  kSubMuck,
  kSubMachines,
  kSubRuts,
  kSubMuckNoise,
};

// ---------------------------------------------------------------------------------------------
// Cross-section

// A roof lamp as a near-infrared source: a 36 W fluorescent fitting with ~0.4 % of its power
// (0.15 W) in the 850 +- 20 nm band of the ToF filter (estimate), Lambertian downwards:
// I0 = P / pi.
NirLamp MineLamp(const Vec3& position_m) {
  NirLamp lamp;
  lamp.position_m = position_m;
  lamp.axis = -Vec3::UnitZ();
  lamp.intensity_w_sr = 0.15 / core::kPi;
  lamp.cos_exponent = 1;
  return lamp;
}

constexpr double kBelowFloor = 0.3;  // rock walls continue this far under the floor (hidden)
constexpr double kClip = 3.0;        // displacements are clipped at kClip x roughness

double RiseOf(double width, double height) { return std::min(0.2 * width, 0.4 * height); }

// The nominal cross-section as a curve of arc length s: up the left wall (y = +w/2) from below
// the floor, over the elliptic arch, down the right wall. Outward normals point into the rock.
class Profile {
 public:
  struct Sample {
    double y, z, ny, nz;
  };

  Profile(double half_width, double spring, double rise)
      : hw_(half_width), hs_(spring), rise_(rise) {
    const int n = 2048;
    theta_.resize(n + 1);
    arc_.resize(n + 1);
    double s = 0, py = hw_, pz = hs_;
    for (int k = 0; k <= n; ++k) {
      const double t = core::kPi * k / n;
      const double y = hw_ * std::cos(t), z = hs_ + rise_ * std::sin(t);
      s += std::hypot(y - py, z - pz);
      theta_[k] = t;
      arc_[k] = s;
      py = y;
      pz = z;
    }
    wall_ = hs_ + kBelowFloor;
  }

  double length() const { return 2 * wall_ + arc_.back(); }

  Sample At(double s) const {
    if (s <= wall_) return {hw_, -kBelowFloor + s, 1, 0};
    const double arch = arc_.back();
    if (s >= wall_ + arch) return {-hw_, hs_ - (s - wall_ - arch), -1, 0};
    const double t = ThetaAt(s - wall_);
    const double c = std::cos(t), sn = std::sin(t);
    double ny = c / hw_, nz = sn / rise_;
    const double norm = std::hypot(ny, nz);
    return {hw_ * c, hs_ + rise_ * sn, ny / norm, nz / norm};
  }

  // Arc length of the arch point at angle theta (0 = left spring line, pi = right).
  double ArcAtTheta(double theta) const {
    const double k = theta / core::kPi * (theta_.size() - 1);
    const int i = std::clamp(static_cast<int>(k), 0, static_cast<int>(theta_.size()) - 2);
    const double f = k - i;
    return wall_ + arc_[i] + f * (arc_[i + 1] - arc_[i]);
  }

 private:
  double ThetaAt(double u) const {
    const auto it = std::lower_bound(arc_.begin(), arc_.end(), u);
    const int i =
        std::clamp(static_cast<int>(it - arc_.begin()), 1, static_cast<int>(arc_.size()) - 1);
    const double f = (u - arc_[i - 1]) / std::max(1e-12, arc_[i] - arc_[i - 1]);
    return theta_[i - 1] + f * (theta_[i] - theta_[i - 1]);
  }

  double hw_, hs_, rise_, wall_ = 0;
  std::vector<double> theta_, arc_;
};

// A side opening: a cubby on one side or a cross-cut through both.
struct Cubby {
  double x0 = 0, x1 = 0;  // opening along x (full depth between these)
  int side = 1;           // +1 left, -1 right, 0 both (cross-cut)
  double depth = 3.5;     // beyond the nominal wall
  bool used = false;      // taken by a machine or a muck pile
  // Fraction of the full depth at x (smooth over `t` metres outside the opening).
  double Factor(double x, double t) const {
    return SmoothStep(x0 - t, x0, x) * (1 - SmoothStep(x1, x1 + t, x));
  }
};

struct Puddle {
  double x, y, a, b, depth;  // centre, semi-axes along x and y, bowl depth
};
constexpr double kMaxPuddleSemiAxis = 1.6;  // m, along x (the longer axis)

// All derived dimensions of one tunnel.
struct Tunnel {
  double length, width, hw, height, spring, rise, sigma, res, floor_res;
  double floor_dx;       // floor row spacing along x (floor_res, adjusted to span the drift)
  double extension;      // rock tube and floor run this far past both ends (hide the end seams)
  double floor_margin;   // floor half-width beyond the nominal wall
  double inset;          // clearance of the rock's innermost point from the nominal wall
  double support_depth;  // radial depth of the supports
  double envelope;       // infrastructure stays this far inside the nominal profile
  double cubby_height, transition;
  std::vector<Cubby> cubbies;
  std::vector<Puddle> puddles;
};

// Height of the nominal roof (arch above the spring line, walls below) at lateral position y.
double NominalRoofZ(const Tunnel& t, double y) {
  const double q = std::min(1.0, std::abs(y) / t.hw);
  return t.spring + t.rise * std::sqrt(1 - q * q);
}

// The highest z at lateral position y (|y| <= width/2 - d) of points at least d inside the
// nominal cross-section: the square of half-side d around (y, z) stays below the arch, whose
// height only falls towards the walls. Unlike an ellipse with shrunk semi-axes this stays valid
// for arches flatter than d.
double EnvelopeZ(const Tunnel& t, double y, double d) {
  return NominalRoofZ(t, std::min(t.hw, std::abs(y) + d)) - d;
}

// ---------------------------------------------------------------------------------------------
// Floor

class Floor {
 public:
  Floor(const Tunnel& t, uint64_t seed)
      : t_(t),
        fine_(core::Rng(seed, core::Stream::kWorld, kSubFloorNoise).NextU64(), 1.0, 3, 0.5,
              2 * t.floor_res),
        ruts_(core::Rng(seed, core::Stream::kWorld, kSubRuts).NextU64(), 8.0, 3, 0.5, 0.5) {}

  // Floor height without puddle bowls.
  double Base(double x, double y) const {
    double z = 0.008 * fine_(x, y);
    // Two wheel ruts that meander and vary in depth along the drift.
    for (int k = 0; k < 2; ++k) {
      const double sign = k == 0 ? 1.0 : -1.0;
      const double centre = sign * std::min(0.8, 0.3 * t_.width) + 0.12 * ruts_(x, 100.0 * k);
      const double depth = 0.05 * (0.75 + 0.25 * ruts_(x, 100.0 * k + 50.0));
      const double d = (y - centre) / 0.22;
      z -= depth * std::exp(-d * d);
    }
    // A low berm of spill along both walls.
    z += 0.04 * SmoothStep(t_.hw - 0.6, t_.hw, std::abs(y));
    return z;
  }

  double Height(double x, double y) const {
    double z = Base(x, y);
    // Puddles are sorted by x and no longer than 2 x kMaxPuddleSemiAxis.
    auto it = std::lower_bound(t_.puddles.begin(), t_.puddles.end(), x - kMaxPuddleSemiAxis,
                               [](const Puddle& p, double v) { return p.x < v; });
    for (; it != t_.puddles.end() && it->x <= x + kMaxPuddleSemiAxis; ++it) {
      const Puddle& p = *it;
      const double u = (x - p.x) / p.a, v = (y - p.y) / p.b;
      const double q2 = u * u + v * v;
      if (q2 < 1) z -= p.depth * (1 - q2) * (1 - q2);
    }
    return z;
  }

  // The water level of a puddle: a little above its deepest point.
  double WaterLevel(const Puddle& p) const { return Base(p.x, p.y) - 0.45 * p.depth; }

 private:
  const Tunnel& t_;
  FractalNoise fine_, ruts_;
};

// ---------------------------------------------------------------------------------------------
// Grids

// A rows x cols grid of vertices point(i, j), rows built in parallel; quads (i, j)-(i+1, j+1)
// are split into two triangles facing (i-direction x j-direction), or the opposite when `flip`.
template <typename PointFn>
TriangleMesh Grid(int64_t rows, int64_t cols, bool flip, int threads, const PointFn& point) {
  TriangleMesh m;
  m.vertices.resize(static_cast<std::size_t>(rows * cols));
  m.triangles.resize(static_cast<std::size_t>((rows - 1) * (cols - 1) * 2));
  core::ParallelFor(rows, 16, threads, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      for (int64_t j = 0; j < cols; ++j) {
        m.vertices[i * cols + j] = point(i, j).template cast<float>();
      }
      if (i + 1 == rows) continue;
      for (int64_t j = 0; j + 1 < cols; ++j) {
        const uint32_t a = static_cast<uint32_t>(i * cols + j);
        const uint32_t b = static_cast<uint32_t>((i + 1) * cols + j);
        const uint32_t c = b + 1, d = a + 1;
        const std::size_t k = static_cast<std::size_t>((i * (cols - 1) + j) * 2);
        if (flip) {
          m.triangles[k] = {a, c, b};
          m.triangles[k + 1] = {a, d, c};
        } else {
          m.triangles[k] = {a, b, c};
          m.triangles[k + 1] = {a, c, d};
        }
      }
    }
  });
  return m;
}

int64_t CountFor(double extent, double step) {
  return std::max<int64_t>(2, static_cast<int64_t>(std::ceil(extent / step - 1e-9)) + 1);
}

// A rectangular patch of floor over [x0, x1] x [y0, y1] on the floor grid's x rows.
TriangleMesh FloorPatch(const Tunnel& t, const Floor& floor, double x0, double x1, double y0,
                        double y1, int threads) {
  // Align the x samples with the main floor's rows so that shared edges match exactly.
  const double dx = t.floor_dx;
  const int64_t i0 = static_cast<int64_t>(std::floor((x0 + t.extension) / dx));
  const int64_t i1 = static_cast<int64_t>(std::ceil((x1 + t.extension) / dx));
  const int64_t cols = CountFor(y1 - y0, t.floor_res);
  const double dy = (y1 - y0) / (cols - 1);
  return Grid(i1 - i0 + 1, cols, false, threads, [&](int64_t i, int64_t j) {
    const double x = -t.extension + (i0 + i) * dx;
    const double y = y0 + j * dy;
    return Vec3(x, y, floor.Height(x, y));
  });
}

// ---------------------------------------------------------------------------------------------
// Generation

Tunnel MakeTunnel(const MineTunnelConfig& c) {
  Tunnel t;
  t.length = c.length_m;
  t.width = c.width_m;
  t.hw = 0.5 * c.width_m;
  t.height = c.height_m;
  t.rise = RiseOf(c.width_m, c.height_m);
  t.spring = c.height_m - t.rise;
  t.sigma = c.roughness_m;
  t.res = c.mesh_resolution_m;
  t.floor_res = 2 * c.mesh_resolution_m;
  t.inset = kClip * t.sigma + 0.03;
  t.support_depth = c.support_type == "timber" ? 0.25 : 0.15;
  t.envelope = t.inset + t.support_depth + 0.05;
  t.extension = kClip * t.sigma + 2 * t.res;
  t.floor_margin = kClip * t.sigma + 0.05;
  const double span = t.length + 2 * t.extension;
  t.floor_dx = span / (CountFor(span, t.floor_res) - 1);
  t.cubby_height = std::min(3.0, t.spring - 0.1);
  t.transition = 0.3;
  return t;
}

void PlaceCubbies(const MineTunnelConfig& c, Tunnel* t) {
  if (c.cubby_spacing_m <= 0) return;
  for (int k = 0;; ++k) {
    const double xc = c.cubby_spacing_m * (k + 0.5);
    Cubby cb;
    const bool crosscut = k % 3 == 2;
    const double half = crosscut ? std::min(t->hw, 0.25 * c.cubby_spacing_m)
                                 : std::min(3.5, 0.25 * c.cubby_spacing_m);
    cb.x0 = xc - half;
    cb.x1 = xc + half;
    if (cb.x1 + t->transition + 1.0 > t->length) break;
    cb.side = crosscut ? 0 : (k % 3 == 0 ? 1 : -1);
    cb.depth = crosscut ? 2 * t->width : std::min(3.5, t->width);
    t->cubbies.push_back(cb);
  }
}

void PlacePuddles(const Tunnel& t, uint64_t seed, std::vector<Puddle>* puddles) {
  core::Rng rng(seed, core::Stream::kWorld, kSubPuddles);
  // Roughly one puddle per 20 m, in the ruts; in order of x (Floor::Height relies on it).
  for (double x0 = 2; x0 + 8 < t.length; x0 += 10) {
    const bool here = rng.Uniform() < 0.5;
    Puddle p;
    p.x = x0 + rng.Uniform(0, 8);
    const double side = rng.Uniform() < 0.5 ? 1.0 : -1.0;
    p.y = side * std::min(0.8, 0.3 * t.width) + rng.Uniform(-0.1, 0.1);
    p.a = rng.Uniform(0.6, kMaxPuddleSemiAxis);
    p.b = rng.Uniform(0.25, 0.5);
    p.depth = 0.05;
    if (here) puddles->push_back(p);
  }
}

// The rock surface: walls and roof, pushed out into the side openings.
TriangleMesh RockMesh(const Tunnel& t, const Profile& profile, const FractalNoise& noise,
                      int threads) {
  const double perimeter = profile.length();
  const int64_t cols = CountFor(perimeter, t.res);
  const int64_t rows = CountFor(t.length + 2 * t.extension, t.res);
  const double ds = perimeter / (cols - 1);
  const double dx = (t.length + 2 * t.extension) / (rows - 1);
  struct Column {
    double s;
    Profile::Sample p;
    double opening;  // 1 below the cubby roof, 0 above
  };
  std::vector<Column> columns(cols);
  for (int64_t j = 0; j < cols; ++j) {
    columns[j].s = j * ds;
    columns[j].p = profile.At(j * ds);
    columns[j].opening =
        1 - SmoothStep(t.cubby_height - t.transition, t.cubby_height, columns[j].p.z);
  }
  // How far each row is pushed out into the openings, per side (0 left, 1 right); each opening
  // touches only the rows within its x range.
  std::vector<std::array<double, 2>> push(rows, {0.0, 0.0});
  for (const Cubby& cb : t.cubbies) {
    const int64_t i0 = std::max<int64_t>(
        0, static_cast<int64_t>(std::floor((cb.x0 - t.transition + t.extension) / dx)));
    const int64_t i1 = std::min<int64_t>(
        rows - 1, static_cast<int64_t>(std::ceil((cb.x1 + t.transition + t.extension) / dx)));
    for (int64_t i = i0; i <= i1; ++i) {
      const double amount = cb.depth * cb.Factor(-t.extension + i * dx, t.transition);
      if (cb.side >= 0) push[i][0] = std::max(push[i][0], amount);
      if (cb.side <= 0) push[i][1] = std::max(push[i][1], amount);
    }
  }
  const double limit = kClip * t.sigma;
  return Grid(rows, cols, false, threads, [&](int64_t i, int64_t j) {
    const double x = -t.extension + i * dx;
    const Column& c = columns[j];
    const double d = std::clamp(t.sigma * noise(x, c.s), -limit, limit);
    double y = c.p.y + d * c.p.ny;
    const double z = c.p.z + d * c.p.nz;
    if (c.opening > 0 && std::abs(c.p.y) > 1e-9) {
      y += c.p.y > 0 ? push[i][0] * c.opening : -push[i][1] * c.opening;
    }
    return Vec3(x, y, z);
  });
}

// Rock displacement along the outward normal at (x, s), as on the rock grid (no openings).
double Displacement(const Tunnel& t, const FractalNoise& noise, double x, double s) {
  const double limit = kClip * t.sigma;
  return std::clamp(t.sigma * noise(x, s), -limit, limit);
}

// Roof bolts (plate and protruding end) in rows of five across the arch, every metre.
TriangleMesh RoofBolts(const Tunnel& t, const Profile& profile, const FractalNoise& noise,
                       double support_spacing) {
  TriangleMesh m;
  const std::array<double, 5> angles_deg = {25, 57.5, 90, 122.5, 155};
  int row = 0;
  for (double x = 0.5; x < t.length - 0.3; x += 1.0, ++row) {
    if (support_spacing > 0) {
      const double k = std::round(x / support_spacing);
      if (k >= 1 && std::abs(x - k * support_spacing) < 0.3) continue;
    }
    for (std::size_t a = 0; a < angles_deg.size(); ++a) {
      const double theta = core::DegToRad(angles_deg[a] + (row % 2 ? 8.0 : 0.0));
      const double s = profile.ArcAtTheta(theta);
      const Profile::Sample p = profile.At(s);
      const Vec3 n(0, p.ny, p.nz);
      const Vec3 surface = Vec3(x, p.y, p.z) + Displacement(t, noise, x, s) * n;
      const Mat3 R = FrameFromZ(-n);
      m.Append(MakeBoxAt(surface - 0.025 * n, Vec3(0.15, 0.15, 0.012), R));
      m.Append(MakeCylinderBetween(surface - 0.03 * n, surface - 0.07 * n, 0.012, 8));
    }
  }
  return m;
}

// Weld mesh on the arch: thin flat wires (6 mm ribbons) 1.5 cm off the rock, 0.15 m apart.
TriangleMesh RoofMesh(const Tunnel& t, const Profile& profile, const FractalNoise& noise) {
  TriangleMesh m;
  const double s0 = profile.ArcAtTheta(core::DegToRad(20));
  const double s1 = profile.ArcAtTheta(core::DegToRad(160));
  const double spacing = 0.15, half = 0.003, offset = 0.015;
  auto point = [&](double x, double s) {
    const Profile::Sample p = profile.At(s);
    const Vec3 n(0, p.ny, p.nz);
    return Vec3(Vec3(x, p.y, p.z) + (Displacement(t, noise, x, s) - offset) * n);
  };
  // A ribbon through the points, widened along `side_of(k)`, facing into the drift.
  auto ribbon = [&](const std::vector<Vec3>& pts, const std::vector<Vec3>& widths) {
    const uint32_t base = static_cast<uint32_t>(m.vertices.size());
    for (std::size_t k = 0; k < pts.size(); ++k) {
      m.vertices.push_back((pts[k] - half * widths[k]).cast<float>());
      m.vertices.push_back((pts[k] + half * widths[k]).cast<float>());
    }
    for (uint32_t k = 0; k + 1 < pts.size(); ++k) {
      const uint32_t a = base + 2 * k;
      m.triangles.push_back({a, a + 2, a + 3});
      m.triangles.push_back({a, a + 3, a + 1});
    }
  };
  // Wires across the drift, following the arch at fixed x.
  const int across_samples = static_cast<int>(std::ceil((s1 - s0) / 0.25)) + 1;
  for (double x = 0.3; x < t.length - 0.3; x += spacing) {
    std::vector<Vec3> pts, widths;
    for (int k = 0; k < across_samples; ++k) {
      pts.push_back(point(x, s0 + (s1 - s0) * k / (across_samples - 1)));
      widths.push_back(-Vec3::UnitX());
    }
    ribbon(pts, widths);
  }
  // Wires along the drift at fixed arc length.
  for (double s = s0; s <= s1 + 1e-9; s += spacing) {
    const Profile::Sample p = profile.At(s);
    const Vec3 tangent = Vec3(0, -p.nz, p.ny);  // along the profile, left to right
    std::vector<Vec3> pts, widths;
    for (double x = 0.3; x < t.length - 0.3 + 1e-9; x += 0.5) {
      pts.push_back(point(x, s));
      widths.push_back(tangent);
    }
    if (pts.size() >= 2) ribbon(pts, widths);
  }
  return m;
}

// A steel arch set: posts up the walls and an arch, all one I-beam-sized box section whose
// centre line runs `mid` inside the nominal profile.
TriangleMesh SteelSet(const Tunnel& t, double x) {
  const double mid = t.inset + 0.5 * t.support_depth;
  const double a = t.hw - mid;
  std::vector<Vec3> pts;
  pts.push_back(Vec3(x, a, -0.1));
  for (int k = 0; k <= 32; ++k) {
    const double y = a * std::cos(core::kPi * k / 32);
    pts.push_back(Vec3(x, y, EnvelopeZ(t, y, mid)));
  }
  pts.push_back(Vec3(x, -a, -0.1));
  return MakeSweptBeam(pts, Vec3::UnitX(), 0.15, t.support_depth);
}

// A timber set: two square posts and a cap beam across the drift under the spring line.
TriangleMesh TimberSet(const Tunnel& t, double x) {
  const double s = t.support_depth;  // square timbers
  const double outer = t.hw - t.inset;
  const double top = EnvelopeZ(t, outer, t.inset);
  TriangleMesh m;
  for (double sign : {1.0, -1.0}) {
    m.Append(MakeBoxBetween(Vec3(x - 0.5 * s, sign > 0 ? outer - s : -outer, -0.1),
                            Vec3(x + 0.5 * s, sign > 0 ? outer : -outer + s, top - s)));
  }
  m.Append(MakeBoxBetween(Vec3(x - 0.5 * s, -outer, top - s), Vec3(x + 0.5 * s, outer, top)));
  return m;
}

// Points of a cable sagging between hangers every `span` metres (parabolic sag).
std::vector<Vec3> SaggingCable(double x0, double x1, double y, double z, double span, double sag) {
  std::vector<Vec3> pts;
  for (double x = x0; x <= x1 + 1e-9; x += 0.25) {
    const double u = std::fmod(x - x0, span) / span;
    pts.push_back(Vec3(x, y, z - 4 * sag * u * (1 - u)));
  }
  return pts;
}

// A heightfield pile of broken rock over a disc of radius r at (xc, yc), peak height h.
TriangleMesh MuckPile(const Tunnel& t, const Floor& floor, const FractalNoise& noise, double xc,
                      double yc, double r, double h, int threads) {
  const double res = std::max(t.floor_res, 0.05);
  const int64_t n = CountFor(2.1 * r, res);
  const double step = 2.1 * r / (n - 1);
  return Grid(n, n, false, threads, [&](int64_t i, int64_t j) {
    const double x = xc - 1.05 * r + i * step, y = yc - 1.05 * r + j * step;
    const double q = std::hypot(x - xc, y - yc) / r;
    const double base = floor.Height(x, y);
    if (q >= 1) return Vec3(x, y, base - 0.03);  // skirt under the floor
    const double shape = 1 - std::pow(q, 1.6);
    return Vec3(x, y, base + h * shape * (1 + 0.25 * noise(x, y)));
  });
}

// Bakes a parked vehicle into static objects: one per material, one instance id for all.
void AddParkedMachine(const VehicleModel& model, const core::Transform& X_WV,
                      const std::string& name, const MaterialLibrary& materials,
                      StaticBuilder* out) {
  const uint16_t id = out->NewId(name);
  std::vector<int> material_order;
  std::vector<TriangleMesh> meshes;
  for (std::size_t p = 0; p < model.parts.size(); ++p) {
    const int mat = model.parts[p].material;
    auto it = std::find(material_order.begin(), material_order.end(), mat);
    std::size_t k = static_cast<std::size_t>(it - material_order.begin());
    if (it == material_order.end()) {
      material_order.push_back(mat);
      meshes.emplace_back();
    }
    meshes[k].Append(model.parts[p].mesh, X_WV * model.X_VP[p]);
  }
  for (std::size_t k = 0; k < meshes.size(); ++k) {
    const std::string& mat = materials[material_order[k]].name;
    out->Add(name + "_" + mat, std::move(meshes[k]), mat, id);
  }
}

// The rock tube (walls and roof) and the drift floor.
void AddRockAndFloor(const Tunnel& t, const Profile& profile, const FractalNoise& rock_noise,
                     const Floor& floor, int threads, StaticBuilder* out) {
  out->Add("rock", RockMesh(t, profile, rock_noise, threads), "rock");
  const double half = t.hw + t.floor_margin;
  const int64_t rows = CountFor(t.length + 2 * t.extension, t.floor_dx);
  const int64_t cols = CountFor(2 * half, t.floor_res);
  const double dy = 2 * half / (cols - 1);
  out->Add("floor",
           Grid(rows, cols, false, threads,
                [&](int64_t i, int64_t j) {
                  const double x = -t.extension + i * t.floor_dx;
                  const double y = -half + j * dy;
                  return Vec3(x, y, floor.Height(x, y));
                }),
           "wet_floor");
}

// The two end faces: the back wall at x = 0 and the face at length_m.
void AddEndFaces(const Tunnel& t, const FractalNoise& end_noise, int threads, StaticBuilder* out) {
  for (int end = 0; end < 2; ++end) {
    const double x_end = end == 0 ? 0.0 : t.length;
    const double half = t.hw + kClip * t.sigma + 0.1;
    const double z0 = -kBelowFloor, z1 = t.height + kClip * t.sigma + 0.1;
    const int64_t rows = CountFor(2 * half, t.res), cols = CountFor(z1 - z0, t.res);
    const double dy = 2 * half / (rows - 1), dz = (z1 - z0) / (cols - 1);
    const double limit = kClip * t.sigma;
    const double outward = end == 0 ? -1.0 : 1.0;
    TriangleMesh face = Grid(rows, cols, end == 1, threads, [&](int64_t i, int64_t j) {
      const double y = -half + i * dy, z = z0 + j * dz;
      const double d = std::clamp(t.sigma * end_noise(y + 1000.0 * end, z), -limit, limit);
      return Vec3(x_end + outward * d, y, z);
    });
    out->Add(end == 0 ? "back_wall" : "face", std::move(face), "rock");
  }
}

// Floors of the side openings, continuing the drift floor beyond its edges.
void AddCubbyFloors(const Tunnel& t, const Floor& floor, int threads, StaticBuilder* out) {
  for (std::size_t k = 0; k < t.cubbies.size(); ++k) {
    const Cubby& cb = t.cubbies[k];
    const uint16_t id = out->NewId("cubby floor");
    for (int side : {1, -1}) {
      if (cb.side != 0 && cb.side != side) continue;
      const double y_in = t.hw + t.floor_margin, y_out = t.hw + cb.depth + t.floor_margin;
      const double x0 = cb.x0 - t.transition - t.res, x1 = cb.x1 + t.transition + t.res;
      TriangleMesh patch = side > 0 ? FloorPatch(t, floor, x0, x1, y_in, y_out, threads)
                                    : FloorPatch(t, floor, x0, x1, -y_out, -y_in, threads);
      out->Add("cubby_floor_" + std::to_string(k) + (side > 0 ? "_l" : "_r"), std::move(patch),
               "mud", id);
    }
  }
}

// Puddles: water planes a little above the bottom of their bowls; where the floor is higher it
// hides the water, so the shoreline follows the floor.
void AddPuddles(const Tunnel& t, const Floor& floor, StaticBuilder* out) {
  for (std::size_t k = 0; k < t.puddles.size(); ++k) {
    const Puddle& p = t.puddles[k];
    const double level = floor.WaterLevel(p);
    TriangleMesh water;
    water.vertices.push_back(Vec3(p.x, p.y, level).cast<float>());
    const int n = 24;
    for (int s = 0; s < n; ++s) {
      const double a = 2 * core::kPi * s / n;
      water.vertices.push_back(
          Vec3(p.x + 1.1 * p.a * std::cos(a), p.y + 1.1 * p.b * std::sin(a), level).cast<float>());
    }
    for (uint32_t s = 0; s < n; ++s) water.triangles.push_back({0, 1 + s, 1 + (s + 1) % n});
    out->Add("puddle_" + std::to_string(k), std::move(water), "puddle_water");
  }
}

// Ground support: bolts and mesh in the roof, arch or timber sets.
void AddGroundSupport(const MineTunnelConfig& config, const Tunnel& t, const Profile& profile,
                      const FractalNoise& rock_noise, StaticBuilder* out) {
  out->Add("roof_bolts", RoofBolts(t, profile, rock_noise, config.support_spacing_m), "bolt_steel");
  out->Add("roof_mesh", RoofMesh(t, profile, rock_noise), "galvanised_mesh");
  if (config.support_spacing_m > 0) {
    const bool steel = config.support_type == "steel";
    for (int k = 1; k * config.support_spacing_m <= t.length - 0.5; ++k) {
      const double x = k * config.support_spacing_m;
      char name[32];
      std::snprintf(name, sizeof(name), "support_%03d", k);
      out->Add(name, steel ? SteelSet(t, x) : TimberSet(t, x), steel ? "steel_support" : "timber");
    }
  }
}

// Ventilation duct hung under the roof left of the crown, in 6 m sections with flanges; smooth
// cylinders (shading normals), so that it mirrors like a duct, not a 32-sided prism.
void AddDuct(const Tunnel& t, StaticBuilder* out) {
  const double r = std::clamp(0.09 * t.width, 0.3, 0.6);
  const double y = 0.25 * t.width;
  double zc = 1e9;
  for (int k = -8; k <= 8; ++k) {
    const double phi = 0.5 * core::kPi * k / 8;
    zc = std::min(zc, EnvelopeZ(t, y + r * std::sin(phi), t.envelope) - r * std::cos(phi));
  }
  TriangleMesh duct;
  for (double x = 0.5; x < t.length - 0.5; x += 6.0) {
    const double x1 = std::min(x + 6.0, t.length - 0.5);
    duct.Append(MakeCylinderBetween(Vec3(x, y, zc), Vec3(x1 - 0.01, y, zc), r, 32));
    duct.Append(MakeCylinderBetween(Vec3(x, y, zc), Vec3(x + 0.05, y, zc), r + 0.03, 32));
  }
  out->Add("vent_duct", std::move(duct), "galvanised_duct");
}

// Services: pipes on brackets on the right wall, cables on hangers on the left wall.
void AddServices(const Tunnel& t, StaticBuilder* out) {
  const double wall = t.hw - t.inset;       // rock clearance line
  const double inside = t.hw - t.envelope;  // inside the supports
  const double x0 = 0.5, x1 = t.length - 0.5;
  TriangleMesh air, water, brackets;
  // Heights for a drift with its spring line at 3 m or more, scaled down in lower ones.
  const double r_air = 0.075, r_water = 0.05;
  // Above head height (people step aside against the walls), below the cables' level.
  const double z_air = std::min({2.0, 0.67 * t.spring, EnvelopeZ(t, inside, t.envelope) - 0.35});
  const double z_water = std::min({2.25, 0.75 * t.spring, EnvelopeZ(t, inside, t.envelope) - 0.1});
  for (double x = x0; x < x1; x += 6.0) {
    const double xe = std::min(x + 6.0, x1);
    air.Append(MakeCylinderBetween(Vec3(x, -(inside - r_air), z_air),
                                   Vec3(xe, -(inside - r_air), z_air), r_air, 16));
    water.Append(MakeCylinderBetween(Vec3(x, -(inside - r_water), z_water),
                                     Vec3(xe, -(inside - r_water), z_water), r_water, 12));
  }
  for (double x = x0 + 1.5; x < x1; x += 3.0) {
    brackets.Append(MakeBoxBetween(Vec3(x - 0.03, -wall, z_air - r_air - 0.04),
                                   Vec3(x + 0.03, -(inside - 2 * r_air), z_air - r_air)));
    brackets.Append(MakeBoxBetween(Vec3(x - 0.03, -wall, z_water - r_water - 0.04),
                                   Vec3(x + 0.03, -(inside - 2 * r_water), z_water - r_water)));
  }
  out->Add("air_pipe", std::move(air), "pvc_pipe");
  out->Add("water_pipe", std::move(water), "steel_pipe");
  out->Add("pipe_brackets", std::move(brackets), "rusted_steel");
  const double span = 3.0;
  const std::array<double, 2> cable_r = {0.025, 0.018};
  const double cable_top = EnvelopeZ(t, inside, t.envelope) - 0.1;
  const std::array<double, 2> cable_z = {std::min({2.2, 0.75 * t.spring, cable_top}),
                                         std::min({2.05, 0.7 * t.spring, cable_top - 0.15})};
  TriangleMesh hangers;
  for (int c = 0; c < 2; ++c) {
    const double y = inside - cable_r[c];
    out->Add(c == 0 ? "cable_a" : "cable_b",
             MakeTube(SaggingCable(x0, x1, y, cable_z[c], span, 0.08), cable_r[c], 8),
             "rubber_cable");
  }
  for (double x = x0; x <= x1 + 1e-9; x += span) {
    hangers.Append(MakeBoxBetween(Vec3(x - 0.01, inside - 0.06, cable_z[1] - 0.03),
                                  Vec3(x + 0.01, wall, cable_z[0] + 0.05)));
  }
  out->Add("cable_hangers", std::move(hangers), "rusted_steel");
}

// Rails on timber sleepers along the centre line.
void AddRails(const Tunnel& t, const Floor& floor, StaticBuilder* out) {
  TriangleMesh rails, sleepers;
  const double gauge_half = 0.45, top = 0.07;
  for (double x = 0.5; x < t.length - 0.5; x += 0.7) {
    const double z0 = floor.Height(x, 0) - 0.06;
    sleepers.Append(
        MakeBoxBetween(Vec3(x - 0.1, -0.75, std::min(z0, top - 0.1)), Vec3(x + 0.1, 0.75, top)));
  }
  for (double x = 0.3; x < t.length - 0.3; x += 10.0) {
    const double xe = std::min(x + 10.0, t.length - 0.3);
    for (double sign : {1.0, -1.0}) {
      rails.Append(MakeBoxBetween(Vec3(x, sign * gauge_half - 0.035, top),
                                  Vec3(xe - 0.005, sign * gauge_half + 0.035, top + 0.12)));
    }
  }
  out->Add("rails", std::move(rails), "rusted_steel");
  out->Add("sleepers", std::move(sleepers), "timber");
}

// Lamps under the roof right of the crown, moved off any support they would hit.
void AddLamps(const MineTunnelConfig& config, const Tunnel& t, StaticBuilder* out,
              std::vector<NirLamp>* lamps) {
  const double y = -0.2 * t.width;
  const double z_top = EnvelopeZ(t, y, t.envelope);
  for (int k = 0; (k + 0.5) * config.lamp_spacing_m < t.length - 0.5; ++k) {
    double x = (k + 0.5) * config.lamp_spacing_m;
    if (config.support_spacing_m > 0) {
      const double ks = std::round(x / config.support_spacing_m);
      if (std::abs(x - ks * config.support_spacing_m) < 0.6) x += 0.8;
    }
    const uint16_t id = out->NewId("lamp");
    const std::string name = "lamp_" + std::to_string(k);
    out->Add(name + "_housing",
             MakeBoxBetween(Vec3(x - 0.3, y - 0.08, z_top - 0.08), Vec3(x + 0.3, y + 0.08, z_top)),
             "lamp_housing", id);
    out->Add(name,
             MakeCylinderBetween(Vec3(x - 0.27, y, z_top - 0.115), Vec3(x + 0.27, y, z_top - 0.115),
                                 0.035, 12),
             "lamp_glass", id);
    lamps->push_back(MineLamp(Vec3(x, y, z_top - 0.16)));
  }
}

// Parked machines in the cubbies they fit in (marking them used), else along the left wall.
void AddParkedMachines(const MineTunnelConfig& config, uint64_t seed, const Floor& floor,
                       const World& world, Tunnel* tunnel, StaticBuilder* out) {
  Tunnel& t = *tunnel;
  const VehicleModel machine =
      MakeVehicle(VehicleType::kUtility, world.materials, ParkedMachineMaterials());
  const Vec3 msize = machine.bounds.hi - machine.bounds.lo;
  core::Rng rng(seed, core::Stream::kWorld, kSubMachines);
  for (int k = 0; k < config.parked_machines; ++k) {
    const double heading_flip = rng.Uniform() < 0.5 ? 0.0 : 180.0;
    double heading = heading_flip;
    Vec3 centre;  // of the machine's footprint
    bool placed = false;
    const double roof = t.cubby_height - t.transition - kClip * t.sigma;
    for (Cubby& cb : t.cubbies) {
      if (cb.used || roof < msize.z() + 0.1) continue;
      const double opening = cb.x1 - cb.x0 - 2 * t.transition;
      const double depth = cb.depth - kClip * t.sigma;
      const int side = cb.side == 0 ? 1 : cb.side;
      if (opening >= msize.x() + 0.4 && depth >= msize.y() + 0.3) {
        centre = Vec3(0.5 * (cb.x0 + cb.x1), side * (t.hw + 0.5 * cb.depth), 0);
      } else if (opening >= msize.y() + 0.6 && depth >= msize.x() + 0.6) {
        centre = Vec3(0.5 * (cb.x0 + cb.x1), side * (t.hw + 0.5 * cb.depth), 0);
        heading += 90;
      } else {
        continue;
      }
      cb.used = true;
      placed = true;
      break;
    }
    if (!placed) {
      // Along the left wall, leaving a 2 m lane beside it and clear of the cables above.
      const double lane = 2 * (t.hw - t.envelope) - 0.1 - msize.y();
      if (lane < 1.5 || t.length < msize.x() + 2.0 ||
          EnvelopeZ(t, t.hw - t.envelope, t.envelope) < msize.z() + 0.1) {
        char size[64];
        std::snprintf(size, sizeof(size), "%.1f m wide, %.2f m tall", msize.y(), msize.z());
        throw core::Error(config.where,
                          std::string("world.parked_machines: a parked machine (") + size +
                              ") fits neither in a cubby nor beside the wall of this drift "
                              "with a 1.5 m lane left; use a wider drift, cubbies, or "
                              "parked_machines: 0");
      }
      const double margin = 0.5 * msize.x() + 1.0;
      const double x = rng.Uniform(std::min(margin, 0.5 * t.length),
                                   std::max(t.length - margin, 0.5 * t.length));
      centre = Vec3(x, t.hw - t.envelope - 0.1 - 0.5 * msize.y(), 0);
    }
    // The footprint centre sits at `centre`; the body frame is at the rear axle.
    const Vec3 mid = 0.5 * (machine.bounds.lo + machine.bounds.hi);
    const Mat3 R = core::RotationFromRpyDeg(Vec3(0, 0, heading));
    centre.z() = floor.Height(centre.x(), centre.y());
    core::Transform X_WV = core::Transform::Identity();
    X_WV.linear() = R;
    X_WV.translation() = centre - R * Vec3(mid.x(), mid.y(), 0);
    AddParkedMachine(machine, X_WV, "machine_" + std::to_string(k), world.materials, out);
  }
}

// Muck piles in the remaining cubbies, else against the right wall between supports.
void AddMuckPiles(const MineTunnelConfig& config, uint64_t seed, const Floor& floor, int threads,
                  Tunnel* tunnel, StaticBuilder* out) {
  Tunnel& t = *tunnel;
  core::Rng rng(seed, core::Stream::kWorld, kSubMuck);
  const FractalNoise muck_noise(core::Rng(seed, core::Stream::kWorld, kSubMuckNoise).NextU64(), 0.8,
                                3, 0.5, 2 * t.floor_res);
  for (int k = 0; k < config.muck_piles; ++k) {
    double xc = 0, yc = 0, r = 0, h = 0;
    bool placed = false;
    for (Cubby& cb : t.cubbies) {
      if (cb.used) continue;
      const int side = cb.side == 0 ? (rng.Uniform() < 0.5 ? 1 : -1) : cb.side;
      r = std::min({1.8, 0.45 * (cb.x1 - cb.x0), 0.8 * cb.depth});
      h = std::min(1.2, t.cubby_height - 0.6);
      xc = 0.5 * (cb.x0 + cb.x1);
      yc = side * (t.hw + cb.depth - 0.35 * r);
      cb.used = placed = true;
      break;
    }
    if (!placed) {
      r = rng.Uniform(1.0, 1.4);
      h = rng.Uniform(0.5, 0.8);
      if (config.support_spacing_m > 2 * r + 0.5) {
        const int gaps = std::max(1, static_cast<int>(t.length / config.support_spacing_m) - 1);
        xc = config.support_spacing_m * (1 + static_cast<int>(rng.Below(gaps)) + 0.5);
      } else {
        xc = rng.Uniform(r + 1, std::max(r + 1, t.length - r - 1));
      }
      xc = std::clamp(xc, r + 1, std::max(r + 1, t.length - r - 1));
      yc = -(t.hw - 0.15 * r);
    }
    out->Add("muck_pile_" + std::to_string(k),
             MuckPile(t, floor, muck_noise, xc, yc, r, h, threads), "muck");
  }
}

}  // namespace

const std::vector<std::string>& SupportTypeNames() {
  static const std::vector<std::string> kNames = {"steel", "timber"};
  return kNames;
}

double MineTunnelWallTriangles(const MineTunnelConfig& config) {
  const double perimeter_m = 2.0 * (config.width_m + config.height_m);
  return 2.0 * (config.length_m / config.mesh_resolution_m) *
         (perimeter_m / config.mesh_resolution_m);
}

std::optional<ConfigProblem> MineTunnelConfig::CrossKeyProblem() const {
  const double triangles = MineTunnelWallTriangles(*this);
  if (triangles > kMaxTunnelWallTriangles) {
    return ConfigProblem{"mesh_resolution_m",
                         "of " + core::FormatNumber(mesh_resolution_m) + " m gives about " +
                             core::FormatNumber(std::round(triangles / 1e6)) +
                             " M wall triangles for this tunnel; at most 20 M are allowed (use a "
                             "coarser resolution or a shorter tunnel)"};
  }
  if (!(roughness_m <= 0.05 * std::min(width_m, height_m))) {
    return ConfigProblem{"roughness_m",
                         "must be in [0, 0.05 * min(width_m, height_m)] (the rock is displaced by "
                         "up to 3 x roughness)"};
  }
  return std::nullopt;
}

double MineTunnelSpringHeight(const MineTunnelConfig& config) {
  return config.height_m - RiseOf(config.width_m, config.height_m);
}

void GenerateMineTunnel(const MineTunnelConfig& config, uint64_t seed, World* world, int threads) {
  ValidateConfigOrThrow(config);
  // Dimensions, side openings and puddles: what every surface below depends on.
  Tunnel t = MakeTunnel(config);
  PlaceCubbies(config, &t);
  PlacePuddles(t, seed, &t.puddles);
  // The cross-section, the rock and end-face noise fields and the floor surface.
  const Profile profile(t.hw, t.spring, t.rise);
  const FractalNoise rock_noise(core::Rng(seed, core::Stream::kWorld, kSubRockNoise).NextU64(), 4.0,
                                6, 0.5, 2 * t.res);
  const FractalNoise end_noise(core::Rng(seed, core::Stream::kWorld, kSubEndNoise).NextU64(), 4.0,
                               6, 0.5, 2 * t.res);
  const Floor floor(t, seed);
  StaticBuilder out(world, config.where);

  // The drift's surfaces: rock walls and roof, the floor, the two end faces, the floors of the
  // side openings and the puddles on the floor.
  AddRockAndFloor(t, profile, rock_noise, floor, threads, &out);
  AddEndFaces(t, end_noise, threads, &out);
  AddCubbyFloors(t, floor, threads, &out);
  AddPuddles(t, floor, &out);
  // Ground support in the roof and along the drift.
  AddGroundSupport(config, t, profile, rock_noise, &out);
  // Infrastructure: duct, pipes and cables, rails, lamps.
  if (config.duct) AddDuct(t, &out);
  AddServices(t, &out);
  if (config.rails) AddRails(t, floor, &out);
  if (config.lamp_spacing_m > 0) AddLamps(config, t, &out, &world->lamps);
  // Objects on the floor: parked machines first (they take the cubbies they fit), then muck.
  AddParkedMachines(config, seed, floor, *world, &t, &out);
  AddMuckPiles(config, seed, floor, threads, &t, &out);
}

}  // namespace tofir::scenes
