#include "scenes/generators/calibration_target.h"

#include <algorithm>
#include <string>

#include "core/error.h"

namespace tofir::scenes {
namespace {

void CheckRange(double value, double lo, double hi, const char* name, bool open_lo = false) {
  const bool ok = open_lo ? (value > lo && value <= hi) : (value >= lo && value <= hi);
  if (!ok) {
    throw core::Error(std::string("calibration target: ") + name + " must be in " +
                      (open_lo ? "(" : "[") + std::to_string(lo) + ", " + std::to_string(hi) +
                      "], got " + std::to_string(value));
  }
}

// A rectangle [x0, x1] x [y0, y1] in the plane z = 0 facing +z, appended to `mesh`.
void AppendRect(double x0, double x1, double y0, double y1, TriangleMesh* mesh) {
  const TriangleMesh rect = MakePlane(x1 - x0, y1 - y0);
  core::Transform X = core::Transform::Identity();
  X.translation() = core::Vec3(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0);
  mesh->Append(rect, X);
}

}  // namespace

void CalibrationTargetSpec::Validate() const {
  CheckRange(inner_rows, 2, 50, "inner_rows");
  CheckRange(inner_cols, 2, 50, "inner_cols");
  CheckRange(square_m, 0, 1, "square_m", /*open_lo=*/true);
  CheckRange(border_m, 0, 1, "border_m", /*open_lo=*/true);
  CheckRange(paper_reflectance_nir, 0, 1, "paper_reflectance_nir");
  CheckRange(ink_reflectance_nir, 0, 1, "ink_reflectance_nir");
  CheckRange(paper_emissivity, 0, 1, "paper_emissivity");
  CheckRange(ink_emissivity, 0, 1, "ink_emissivity");
  CheckRange(paper_temperature_K, 0, 1000, "paper_temperature_K", /*open_lo=*/true);
  CheckRange(ink_temperature_K, 0, 1000, "ink_temperature_K", /*open_lo=*/true);
}

std::vector<core::Vec3> CalibrationTargetCorners(const CalibrationTargetSpec& spec) {
  std::vector<core::Vec3> corners;
  corners.reserve(static_cast<std::size_t>(spec.inner_rows) * spec.inner_cols);
  const double s = spec.square_m;
  for (int r = 0; r < spec.inner_rows; ++r) {
    for (int c = 0; c < spec.inner_cols; ++c) {
      corners.emplace_back((c - 0.5 * (spec.inner_cols - 1)) * s,
                           (0.5 * (spec.inner_rows - 1) - r) * s, 0.0);
    }
  }
  return corners;
}

std::array<core::Vec3, 4> CalibrationTargetOutline(const CalibrationTargetSpec& spec) {
  const double hx = 0.5 * spec.width_m(), hy = 0.5 * spec.height_m();
  return {core::Vec3(-hx, hy, 0), core::Vec3(hx, hy, 0), core::Vec3(hx, -hy, 0),
          core::Vec3(-hx, -hy, 0)};
}

CalibrationTargetMeshes MakeCalibrationTargetMeshes(const CalibrationTargetSpec& spec) {
  CalibrationTargetMeshes meshes;
  const int squares_x = spec.inner_cols + 1, squares_y = spec.inner_rows + 1;
  const double s = spec.square_m;
  // Square edges: x_j = (j - squares_x / 2) s, y_i = (squares_y / 2 - i) s, so that the inner
  // corners fall exactly on CalibrationTargetCorners and neighbouring tiles share their edges
  // bit for bit (no ray slips between them).
  auto edge_x = [&](int j) { return (j - 0.5 * squares_x) * s; };
  auto edge_y = [&](int i) { return (0.5 * squares_y - i) * s; };
  for (int i = 0; i < squares_y; ++i) {
    for (int j = 0; j < squares_x; ++j) {
      TriangleMesh* mesh = ((i + j) % 2 == 0) ? &meshes.ink : &meshes.paper;
      AppendRect(edge_x(j), edge_x(j + 1), edge_y(i + 1), edge_y(i), mesh);
    }
  }
  // The paper border: top and bottom strips span the full width, the sides fill between them.
  const double x0 = edge_x(0), x1 = edge_x(squares_x);
  const double y_top = edge_y(0), y_bottom = edge_y(squares_y);
  const double b = spec.border_m;
  AppendRect(x0 - b, x1 + b, y_top, y_top + b, &meshes.paper);
  AppendRect(x0 - b, x1 + b, y_bottom - b, y_bottom, &meshes.paper);
  AppendRect(x0 - b, x0, y_bottom, y_top, &meshes.paper);
  AppendRect(x1, x1 + b, y_bottom, y_top, &meshes.paper);
  return meshes;
}

int AddCalibrationTarget(const CalibrationTargetSpec& spec, World* world) {
  TOFIR_CHECK(world != nullptr);
  spec.Validate();

  Material paper;
  paper.name = "calibration_paper";
  paper.reflectance_nir = spec.paper_reflectance_nir;
  paper.emissivity = spec.paper_emissivity;
  paper.temperature_source = TemperatureSource::kFixed;
  paper.temperature_K = spec.paper_temperature_K;
  paper.semantic_class = SemanticClass::kCalibrationTarget;
  Material ink = paper;
  ink.name = "calibration_ink";
  ink.reflectance_nir = spec.ink_reflectance_nir;
  ink.emissivity = spec.ink_emissivity;
  ink.temperature_K = spec.ink_temperature_K;
  const int paper_id = world->materials.Add(paper);
  const int ink_id = world->materials.Add(ink);

  uint16_t instance_id = kFirstActorInstance;
  for (const Actor& a : world->actors) {
    instance_id = std::max<uint16_t>(instance_id, static_cast<uint16_t>(a.instance_id + 1));
  }
  CalibrationTargetMeshes meshes = MakeCalibrationTargetMeshes(spec);
  Actor target;
  target.name = "calibration_target";
  target.kind = ActorKind::kProp;
  target.instance_id = instance_id;
  target.parts.push_back(ActorPart{"paper", std::move(meshes.paper), paper_id});
  target.parts.push_back(ActorPart{"ink", std::move(meshes.ink), ink_id});
  world->actors.push_back(std::move(target));
  return static_cast<int>(world->actors.size()) - 1;
}

void PoseCalibrationTarget(int actor, const core::Transform& X_WT, WorldPose* pose) {
  TOFIR_CHECK(pose != nullptr && actor >= 0);
  const std::size_t n = static_cast<std::size_t>(actor) + 1;
  if (pose->X_WP.size() < n) pose->X_WP.resize(n);
  if (pose->X_WA.size() < n) pose->X_WA.resize(n, core::Transform::Identity());
  pose->X_WP[actor].assign(2, X_WT);  // parts "paper" and "ink"
  pose->X_WA[actor] = X_WT;
}

}  // namespace tofir::scenes
