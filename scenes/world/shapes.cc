#include "scenes/world/shapes.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"

namespace tofir::scenes {

using core::Mat3;
using core::Vec3;
using core::Vec3f;

TriangleMesh MakeBoxAt(const Vec3& center, const Vec3& size_m, const Mat3& R) {
  TriangleMesh m = MakeBox(size_m);
  core::Transform X = core::Transform::Identity();
  X.linear() = R;
  X.translation() = center;
  m.Transform(X);
  return m;
}

TriangleMesh MakeBoxBetween(const Vec3& lo, const Vec3& hi) {
  return MakeBoxAt(0.5 * (lo + hi), (hi - lo).cwiseAbs());
}

Mat3 FrameFromZ(const Vec3& z_axis) {
  const Vec3 z = z_axis.normalized();
  // Pick the world axis least aligned with z to build x from.
  const Vec3 helper = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 y = z.cross(helper).normalized();
  const Vec3 x = y.cross(z);
  Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

TriangleMesh MakeCylinderBetween(const Vec3& a, const Vec3& b, double radius_m, int segments) {
  const Vec3 d = b - a;
  const double length = d.norm();
  TOFIR_CHECK(length > 0);
  TriangleMesh m = MakeCylinder(radius_m, length, segments);
  core::Transform X = core::Transform::Identity();
  X.linear() = FrameFromZ(d / length);
  X.translation() = 0.5 * (a + b);
  m.Transform(X);
  return m;
}

TriangleMesh MakeTube(const std::vector<Vec3>& points, double radius_m, int segments) {
  TOFIR_CHECK(points.size() >= 2);
  const int n = static_cast<int>(points.size());
  TriangleMesh m;
  std::vector<Vec3f> ring_normals;  // [vertex of the rings]
  // A rotation-minimising frame carried along the polyline keeps the rings untwisted.
  const Mat3 R = FrameFromZ((points[1] - points[0]).normalized());
  Vec3 u = R.col(0), v = R.col(1);
  for (int i = 0; i < n; ++i) {
    Vec3 t;
    if (i == 0) {
      t = (points[1] - points[0]).normalized();
    } else if (i == n - 1) {
      t = (points[i] - points[i - 1]).normalized();
    } else {
      t = ((points[i] - points[i - 1]).normalized() + (points[i + 1] - points[i]).normalized())
              .normalized();
    }
    // Project the previous frame onto the new cross-section.
    u = (u - u.dot(t) * t).normalized();
    v = t.cross(u);
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * core::kPi * s / segments;
      const Vec3 radial = std::cos(a) * u + std::sin(a) * v;
      m.vertices.push_back((points[i] + radius_m * radial).cast<float>());
      ring_normals.push_back(radial.normalized().cast<float>());
    }
  }
  auto idx = [&](int ring, int s) {
    return static_cast<uint32_t>(ring * segments + (s % segments));
  };
  // The side is smooth: each corner takes its ring point's radial direction.
  auto add_side = [&](std::array<uint32_t, 3> t) {
    m.triangles.push_back(t);
    m.normals.push_back({ring_normals[t[0]], ring_normals[t[1]], ring_normals[t[2]]});
  };
  for (int r = 0; r + 1 < n; ++r) {
    for (int s = 0; s < segments; ++s) {
      add_side({idx(r, s), idx(r, s + 1), idx(r + 1, s + 1)});
      add_side({idx(r, s), idx(r + 1, s + 1), idx(r + 1, s)});
    }
  }
  // End caps as flat fans around their centres.
  const uint32_t c0 = static_cast<uint32_t>(m.vertices.size());
  m.vertices.push_back(points.front().cast<float>());
  const uint32_t c1 = static_cast<uint32_t>(m.vertices.size());
  m.vertices.push_back(points.back().cast<float>());
  for (int s = 0; s < segments; ++s) {
    m.triangles.push_back({c0, idx(0, s + 1), idx(0, s)});
    m.triangles.push_back({c1, idx(n - 1, s), idx(n - 1, s + 1)});
  }
  m.normals.resize(m.triangles.size(), {Vec3f::Zero(), Vec3f::Zero(), Vec3f::Zero()});
  return m;
}

TriangleMesh MakeSweptBeam(const std::vector<Vec3>& points, const Vec3& binormal, double width_m,
                           double depth_m) {
  TOFIR_CHECK(points.size() >= 2);
  const int n = static_cast<int>(points.size());
  const Vec3 b = binormal.normalized();
  TriangleMesh m;
  for (int i = 0; i < n; ++i) {
    Vec3 t;
    if (i == 0) {
      t = (points[1] - points[0]).normalized();
    } else if (i == n - 1) {
      t = (points[i] - points[i - 1]).normalized();
    } else {
      t = ((points[i] - points[i - 1]).normalized() + (points[i + 1] - points[i]).normalized())
              .normalized();
    }
    const Vec3 nrm = t.cross(b);
    // At a bend the cross-section is widened so that the beam keeps its depth (a mitre joint).
    const Vec3 seg = (i == 0 ? points[1] - points[0] : points[i] - points[i - 1]).normalized();
    const double mitre = 1.0 / std::max(0.2, t.dot(seg));
    const double hw = 0.5 * width_m, hd = 0.5 * depth_m * mitre;
    // Corners counter-clockwise around t: (+b,+n), (-b,+n), (-b,-n), (+b,-n), as b x n = t.
    for (const auto& c : {std::pair<double, double>{hw, hd}, {-hw, hd}, {-hw, -hd}, {hw, -hd}}) {
      m.vertices.push_back((points[i] + c.first * b + c.second * nrm).cast<float>());
    }
  }
  auto idx = [](int ring, int s) { return static_cast<uint32_t>(ring * 4 + (s % 4)); };
  for (int r = 0; r + 1 < n; ++r) {
    for (int s = 0; s < 4; ++s) {
      m.triangles.push_back({idx(r, s), idx(r, s + 1), idx(r + 1, s + 1)});
      m.triangles.push_back({idx(r, s), idx(r + 1, s + 1), idx(r + 1, s)});
    }
  }
  // End caps.
  m.triangles.push_back({idx(0, 0), idx(0, 2), idx(0, 1)});
  m.triangles.push_back({idx(0, 0), idx(0, 3), idx(0, 2)});
  m.triangles.push_back({idx(n - 1, 0), idx(n - 1, 1), idx(n - 1, 2)});
  m.triangles.push_back({idx(n - 1, 0), idx(n - 1, 2), idx(n - 1, 3)});
  return m;
}

TriangleMesh MakeLathe(const std::vector<std::pair<double, double>>& profile, int segments) {
  TOFIR_CHECK(profile.size() >= 2);
  TriangleMesh m;
  const int n = static_cast<int>(profile.size());
  // Ring k of the profile point; poles (radius 0) get a single vertex.
  std::vector<uint32_t> first(n);
  std::vector<bool> pole(n);
  for (int i = 0; i < n; ++i) {
    first[i] = static_cast<uint32_t>(m.vertices.size());
    pole[i] = profile[i].first <= 0;
    if (pole[i]) {
      m.vertices.push_back(Vec3f(0, 0, static_cast<float>(profile[i].second)));
      continue;
    }
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * core::kPi * s / segments;
      m.vertices.push_back(
          Vec3(profile[i].first * std::cos(a), profile[i].first * std::sin(a), profile[i].second)
              .cast<float>());
    }
  }
  auto at = [&](int i, int s) {
    return pole[i] ? first[i] : first[i] + static_cast<uint32_t>(s % segments);
  };
  // Quads between consecutive rings; the outward side is to the right of the profile's walk
  // (for a bottom-to-top walk at positive radius, the normal points away from the axis).
  for (int i = 0; i + 1 < n; ++i) {
    if (pole[i] && pole[i + 1]) continue;
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = at(i, s), b = at(i, s + 1), c = at(i + 1, s + 1), d = at(i + 1, s);
      if (!pole[i]) m.triangles.push_back({a, b, c});      // a pole ring has a == b
      if (!pole[i + 1]) m.triangles.push_back({a, c, d});  // and c == d
    }
  }
  // Flat caps where an end is not a pole.
  auto cap = [&](int i, bool bottom) {
    const uint32_t c = static_cast<uint32_t>(m.vertices.size());
    m.vertices.push_back(Vec3f(0, 0, static_cast<float>(profile[i].second)));
    for (int s = 0; s < segments; ++s) {
      if (bottom) {
        m.triangles.push_back({c, at(i, s + 1), at(i, s)});
      } else {
        m.triangles.push_back({c, at(i, s), at(i, s + 1)});
      }
    }
  };
  if (!pole[0]) cap(0, true);
  if (!pole[n - 1]) cap(n - 1, false);
  return m;
}

TriangleMesh MakeEllipsoid(const Vec3& semi_axes_m, int segments, int rings) {
  TriangleMesh m = MakeSphere(1.0, segments, rings);
  ScaleMesh(semi_axes_m, &m);
  return m;
}

TriangleMesh MakeRoundedBlock(const Vec3& size_m, int segments, int rings) {
  const double r = 0.5 * std::min(size_m.x(), size_m.y());
  const double cylinder = std::max(0.0, size_m.z() - 2 * r);
  TriangleMesh m = MakeCapsule(r, cylinder, segments, rings);
  // Ends shorter than the hemispheres (a flat block) are squashed along z instead.
  const double z_scale = size_m.z() < 2 * r ? size_m.z() / (2 * r) : 1.0;
  ScaleMesh(Vec3(0.5 * size_m.x() / r, 0.5 * size_m.y() / r, z_scale), &m);
  return m;
}

void ScaleMesh(const Vec3& scale, TriangleMesh* mesh) {
  const Vec3f s = scale.cast<float>();
  for (Vec3f& v : mesh->vertices) v = v.cwiseProduct(s);
  TransformNormals(scale.asDiagonal(), mesh);
}

}  // namespace tofir::scenes
