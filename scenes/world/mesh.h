// Triangle meshes and the primitive shapes analytic scenes are built from.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/math.h"

namespace tofir::scenes {

struct Bounds {
  core::Vec3 lo = core::Vec3::Constant(1e300);
  core::Vec3 hi = core::Vec3::Constant(-1e300);
  void Extend(const core::Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void Extend(const Bounds& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  bool Empty() const { return lo.x() > hi.x(); }
};

struct TriangleMesh {
  std::vector<core::Vec3f> vertices;               // metres, in the mesh's own frame
  std::vector<std::array<uint32_t, 3>> triangles;  // counter-clockwise seen from outside
  // Optional shading normals of a mesh that approximates a smooth surface: empty (every triangle
  // flat), or one unit normal per triangle corner, [triangle][corner], pointing outside. Per
  // corner rather than per vertex, so that a crease (a cylinder's rim) needs no second vertex
  // and the vertices, triangles and everything built from them stay as they are. A triangle
  // whose corner normals are zero is flat (its shading normal is the geometric one).
  std::vector<std::array<core::Vec3f, 3>> normals;

  std::size_t TriangleCount() const { return triangles.size(); }
  Bounds ComputeBounds() const;
  // Appends `other` with its vertices (and normals) transformed by X (amortised linear over many
  // appends). When only one of the two has normals, the other's triangles become flat ones.
  void Append(const TriangleMesh& other, const core::Transform& X = core::Transform::Identity());
  // Moves the vertices by X and turns the normals with X's inverse transpose (renormalised).
  void Transform(const core::Transform& X);
};

// The shading normals of `mesh` turned by the linear map A of its vertices (normals by A's inverse
// transpose, renormalised; zero normals stay zero).
void TransformNormals(const core::Mat3& A, TriangleMesh* mesh);

// Primitives centred at the origin of their frame. Box and plane are flat; sphere, capsule and
// the cylinder's side carry the shading normals of the smooth surface they approximate (the
// cylinder's caps are flat).
TriangleMesh MakeBox(const core::Vec3& size_m);
// A rectangle in the z = 0 plane facing +z, size x by y.
TriangleMesh MakePlane(double size_x_m, double size_y_m);
TriangleMesh MakeSphere(double radius_m, int segments = 24, int rings = 12);
// Capsule along z: cylinder of `length_m` between the hemisphere centres.
TriangleMesh MakeCapsule(double radius_m, double length_m, int segments = 16, int rings = 6);
// Cylinder along z with caps, height h centred at the origin.
TriangleMesh MakeCylinder(double radius_m, double height_m, int segments = 16);

}  // namespace tofir::scenes
