// Shape helpers shared by the procedural generators (mine tunnel, office, people, vehicles):
// oriented boxes, cylinders between two points, tubes along polylines, lathes and scaled
// primitives. Every shape is a closed TriangleMesh, counter-clockwise seen from outside, built
// from its arguments alone (no randomness). Shapes that approximate a smooth surface carry its
// shading normals (TriangleMesh::normals): the sides of cylinders and tubes, ellipsoids and
// rounded blocks; boxes, beams, lathes (whose profiles may have creases) and all caps are flat.
#pragma once

#include <utility>
#include <vector>

#include "core/math.h"
#include "scenes/world/mesh.h"

namespace tofir::scenes {

// A box of full extents `size_m` centred at `center` with orientation R (box axes in the frame
// of the result).
TriangleMesh MakeBoxAt(const core::Vec3& center, const core::Vec3& size_m,
                       const core::Mat3& R = core::Mat3::Identity());
// A box spanning [lo, hi] (axis-aligned).
TriangleMesh MakeBoxBetween(const core::Vec3& lo, const core::Vec3& hi);

// A capped cylinder of radius r whose axis runs from a to b.
TriangleMesh MakeCylinderBetween(const core::Vec3& a, const core::Vec3& b, double radius_m,
                                 int segments = 16);

// A capped tube of radius r along a polyline (at least two points); the cross-section at each
// inner point is perpendicular to the mean of the adjoining segment directions.
TriangleMesh MakeTube(const std::vector<core::Vec3>& points, double radius_m, int segments = 12);

// A beam of rectangular cross-section swept along a polyline (at least two points): the
// cross-section spans `width_m` along `binormal` (which must be perpendicular to every segment,
// e.g. the x axis for a polyline in a y-z plane) and `depth_m` along tangent x binormal. Used for
// steel arch sets and rails.
TriangleMesh MakeSweptBeam(const std::vector<core::Vec3>& points, const core::Vec3& binormal,
                           double width_m, double depth_m);

// A surface of revolution about z from a profile of (radius, z) points; a profile end with
// radius 0 becomes a pole, otherwise it is closed by a flat cap. Profiles run from bottom to
// top (or in any order that keeps the outside on the right of the walking direction in the
// (r, z) half-plane).
TriangleMesh MakeLathe(const std::vector<std::pair<double, double>>& profile, int segments = 24);

// An ellipsoid with semi-axes (a, b, c) along x, y, z centred at the origin.
TriangleMesh MakeEllipsoid(const core::Vec3& semi_axes_m, int segments = 20, int rings = 10);

// A capsule along z with an elliptic cross-section: full extents size_m (x, y, z), rounded ends.
// The ends are hemispheres of radius min(x, y) / 2 scaled to the ellipse.
TriangleMesh MakeRoundedBlock(const core::Vec3& size_m, int segments = 16, int rings = 5);

// Scales every vertex component-wise about the origin.
void ScaleMesh(const core::Vec3& scale, TriangleMesh* mesh);

// A rotation whose z axis is `z_axis` (unit); x is chosen perpendicular, deterministically.
core::Mat3 FrameFromZ(const core::Vec3& z_axis);

}  // namespace tofir::scenes
