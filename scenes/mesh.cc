#include "scenes/mesh.h"

#include <cmath>

namespace tofir::scenes {

using core::Vec3;
using core::Vec3f;

Bounds TriangleMesh::ComputeBounds() const {
  Bounds b;
  for (const Vec3f& v : vertices) b.Extend(v.cast<double>());
  return b;
}

void TriangleMesh::Append(const TriangleMesh& other, const core::Transform& X) {
  // No exact reserve here: generators append thousands of small pieces, and growing
  // geometrically keeps that linear in the final size.
  const uint32_t base = static_cast<uint32_t>(vertices.size());
  const bool identity = X.isApprox(core::Transform::Identity(), 0.0);
  for (const Vec3f& v : other.vertices) {
    vertices.push_back(identity ? v : (X * v.cast<double>()).cast<float>());
  }
  for (const auto& t : other.triangles)
    triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

void TriangleMesh::Transform(const core::Transform& X) {
  for (Vec3f& v : vertices) v = (X * v.cast<double>()).cast<float>();
}

TriangleMesh MakeBox(const Vec3& size_m) {
  const Vec3 h = 0.5 * size_m;
  TriangleMesh m;
  // Each face gets its own four vertices so that normals are exact per face.
  const int axes[3][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}};
  for (const auto& a : axes) {
    for (int sign : {-1, 1}) {
      const uint32_t base = static_cast<uint32_t>(m.vertices.size());
      for (int k = 0; k < 4; ++k) {
        Vec3 p;
        p[a[0]] = sign * h[a[0]];
        const double su = (k == 1 || k == 2) ? 1 : -1;
        const double sv = (k >= 2) ? 1 : -1;
        p[a[1]] = su * h[a[1]];
        p[a[2]] = sv * h[a[2]];
        m.vertices.push_back(p.cast<float>());
      }
      // (u, v) axes a1 x a2 = a0, so counter-clockwise order faces +a0.
      if (sign > 0) {
        m.triangles.push_back({base, base + 1, base + 2});
        m.triangles.push_back({base, base + 2, base + 3});
      } else {
        m.triangles.push_back({base, base + 2, base + 1});
        m.triangles.push_back({base, base + 3, base + 2});
      }
    }
  }
  return m;
}

TriangleMesh MakePlane(double size_x_m, double size_y_m) {
  TriangleMesh m;
  const float hx = static_cast<float>(0.5 * size_x_m), hy = static_cast<float>(0.5 * size_y_m);
  m.vertices = {Vec3f(-hx, -hy, 0), Vec3f(hx, -hy, 0), Vec3f(hx, hy, 0), Vec3f(-hx, hy, 0)};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

namespace {

// A surface of revolution about z from a profile of (radius, z) points, bottom to top; the first
// and last points must have radius 0 (poles).
TriangleMesh Revolve(const std::vector<std::pair<double, double>>& profile, int segments) {
  TriangleMesh m;
  const int n = static_cast<int>(profile.size());
  m.vertices.push_back(Vec3f(0, 0, static_cast<float>(profile.front().second)));
  for (int i = 1; i + 1 < n; ++i) {
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * core::kPi * s / segments;
      m.vertices.push_back(
          Vec3(profile[i].first * std::cos(a), profile[i].first * std::sin(a), profile[i].second)
              .cast<float>());
    }
  }
  const uint32_t top = static_cast<uint32_t>(m.vertices.size());
  m.vertices.push_back(Vec3f(0, 0, static_cast<float>(profile.back().second)));
  const int rings = n - 2;
  auto idx = [&](int ring, int s) {
    return static_cast<uint32_t>(1 + ring * segments + (s % segments));
  };
  for (int s = 0; s < segments; ++s) m.triangles.push_back({0, idx(0, s + 1), idx(0, s)});
  for (int r = 0; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      m.triangles.push_back({idx(r, s), idx(r, s + 1), idx(r + 1, s + 1)});
      m.triangles.push_back({idx(r, s), idx(r + 1, s + 1), idx(r + 1, s)});
    }
  }
  for (int s = 0; s < segments; ++s) {
    m.triangles.push_back({idx(rings - 1, s), idx(rings - 1, s + 1), top});
  }
  return m;
}

}  // namespace

TriangleMesh MakeSphere(double radius_m, int segments, int rings) {
  std::vector<std::pair<double, double>> profile;
  for (int i = 0; i <= rings; ++i) {
    const double theta = core::kPi * i / rings;  // from the south pole
    profile.push_back({radius_m * std::sin(theta), -radius_m * std::cos(theta)});
  }
  profile.front().first = 0;
  profile.back().first = 0;
  return Revolve(profile, segments);
}

TriangleMesh MakeCapsule(double radius_m, double length_m, int segments, int rings) {
  std::vector<std::pair<double, double>> profile;
  const double h = 0.5 * length_m;
  for (int i = 0; i <= rings; ++i) {
    const double theta = 0.5 * core::kPi * i / rings;
    profile.push_back({radius_m * std::sin(theta), -h - radius_m * std::cos(theta)});
  }
  for (int i = 0; i <= rings; ++i) {
    const double theta = 0.5 * core::kPi * i / rings;
    profile.push_back({radius_m * std::cos(theta), h + radius_m * std::sin(theta)});
  }
  profile.front().first = 0;
  profile.back().first = 0;
  return Revolve(profile, segments);
}

TriangleMesh MakeCylinder(double radius_m, double height_m, int segments) {
  const double h = 0.5 * height_m;
  return Revolve({{0, -h}, {radius_m, -h}, {radius_m, h}, {0, h}}, segments);
}

}  // namespace tofir::scenes
