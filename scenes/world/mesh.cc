#include "scenes/world/mesh.h"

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
  const std::size_t first_triangle = triangles.size();
  for (const auto& t : other.triangles)
    triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  if (normals.empty() && other.normals.empty()) return;
  // Flat triangles (zero normals) for the side that had none.
  normals.resize(first_triangle, {Vec3f::Zero(), Vec3f::Zero(), Vec3f::Zero()});
  if (other.normals.empty()) {
    normals.resize(triangles.size(), {Vec3f::Zero(), Vec3f::Zero(), Vec3f::Zero()});
    return;
  }
  normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  if (identity) return;
  const Eigen::Matrix3f N = X.linear().inverse().transpose().cast<float>();
  for (std::size_t i = first_triangle; i < normals.size(); ++i) {
    for (Vec3f& n : normals[i]) n = n == Vec3f::Zero() ? n : Vec3f((N * n).normalized());
  }
}

void TriangleMesh::Transform(const core::Transform& X) {
  for (Vec3f& v : vertices) v = (X * v.cast<double>()).cast<float>();
  TransformNormals(X.linear(), this);
}

void TransformNormals(const core::Mat3& A, TriangleMesh* mesh) {
  if (mesh->normals.empty()) return;
  const Eigen::Matrix3f N = A.inverse().transpose().cast<float>();
  for (auto& corners : mesh->normals) {
    for (Vec3f& n : corners) n = n == Vec3f::Zero() ? n : Vec3f((N * n).normalized());
  }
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
// and last points must have radius 0 (poles). `normals` holds each point's outward unit normal
// in the (radius, z) half-plane, or (0, 0) where the surface has a crease; the band between two
// points gets the smooth normals of its two ends when both have one, else it is flat.
TriangleMesh Revolve(const std::vector<std::pair<double, double>>& profile,
                     const std::vector<std::pair<double, double>>& normals, int segments) {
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
  // The normal of profile point i at angle step s, and the triangle between profile points i
  // and i + 1 with corners (point, step) in order.
  auto normal = [&](int i, int s) -> Vec3f {
    const double a = 2 * core::kPi * (s % segments) / segments;
    return Vec3(normals[i].first * std::cos(a), normals[i].first * std::sin(a), normals[i].second)
        .cast<float>();
  };
  auto add = [&](int i, std::array<std::pair<int, int>, 3> corners) {
    std::array<uint32_t, 3> t;
    std::array<Vec3f, 3> t_normals;
    const bool smooth = (normals[i].first != 0 || normals[i].second != 0) &&
                        (normals[i + 1].first != 0 || normals[i + 1].second != 0);
    for (int k = 0; k < 3; ++k) {
      const auto [point, s] = corners[k];
      t[k] = point == 0 ? 0 : point == n - 1 ? top : idx(point - 1, s);
      t_normals[k] = smooth ? normal(point, s) : Vec3f::Zero();
    }
    m.triangles.push_back(t);
    m.normals.push_back(t_normals);
  };
  for (int s = 0; s < segments; ++s) add(0, {{{0, 0}, {1, s + 1}, {1, s}}});
  for (int r = 0; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      add(r + 1, {{{r + 1, s}, {r + 1, s + 1}, {r + 2, s + 1}}});
      add(r + 1, {{{r + 1, s}, {r + 2, s + 1}, {r + 2, s}}});
    }
  }
  for (int s = 0; s < segments; ++s) add(n - 2, {{{n - 2, s}, {n - 2, s + 1}, {n - 1, 0}}});
  return m;
}

}  // namespace

TriangleMesh MakeSphere(double radius_m, int segments, int rings) {
  std::vector<std::pair<double, double>> profile, normals;
  for (int i = 0; i <= rings; ++i) {
    const double theta = core::kPi * i / rings;  // from the south pole
    profile.push_back({radius_m * std::sin(theta), -radius_m * std::cos(theta)});
    normals.push_back({std::sin(theta), -std::cos(theta)});
  }
  profile.front().first = 0;
  profile.back().first = 0;
  normals.front() = {0, -1};
  normals.back() = {0, 1};
  return Revolve(profile, normals, segments);
}

TriangleMesh MakeCapsule(double radius_m, double length_m, int segments, int rings) {
  std::vector<std::pair<double, double>> profile, normals;
  const double h = 0.5 * length_m;
  for (int i = 0; i <= rings; ++i) {
    const double theta = 0.5 * core::kPi * i / rings;
    profile.push_back({radius_m * std::sin(theta), -h - radius_m * std::cos(theta)});
    normals.push_back({std::sin(theta), -std::cos(theta)});
  }
  for (int i = 0; i <= rings; ++i) {
    const double theta = 0.5 * core::kPi * i / rings;
    profile.push_back({radius_m * std::cos(theta), h + radius_m * std::sin(theta)});
    normals.push_back({std::cos(theta), std::sin(theta)});
  }
  profile.front().first = 0;
  profile.back().first = 0;
  normals.front() = {0, -1};
  normals.back() = {0, 1};
  return Revolve(profile, normals, segments);
}

TriangleMesh MakeCylinder(double radius_m, double height_m, int segments) {
  const double h = 0.5 * height_m;
  // Smooth side, flat caps (the poles have no normal, so the cap bands are flat).
  return Revolve({{0, -h}, {radius_m, -h}, {radius_m, h}, {0, h}}, {{0, 0}, {1, 0}, {1, 0}, {0, 0}},
                 segments);
}

}  // namespace tofir::scenes
