#include "scenes/world/ray_scene.h"

#include <embree3/rtcore_quaternion.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "core/threading.h"

namespace tofir::scenes {
namespace {

// Largest turn of a part within one motion-blurred pose that Embree blends as two matrices
// (SetPose).
constexpr double kMatrixBlurMaxTurn_rad = 0.05;

// Embree reports errors through a callback on the thread that made the failing call; the
// message is kept per thread and turned into core::Error by CheckEmbree() after the call
// returns (throwing through Embree's C API from inside the callback would unwind through code
// that does not expect it).
thread_local std::string t_embree_error;

void OnEmbreeError(void* /*user*/, RTCError code, const char* message) {
  if (code == RTC_ERROR_NONE) return;
  if (!t_embree_error.empty()) t_embree_error += "; ";
  t_embree_error += "Embree error " + std::to_string(static_cast<int>(code)) + ": " +
                    (message != nullptr ? message : "(no message)");
}

// A triangle geometry holding a copy of `mesh`.
RTCGeometry NewTriangleGeometry(RTCDevice device, const TriangleMesh& mesh) {
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.triangles.size()) {
    throw core::Error("mesh has " + std::to_string(mesh.normals.size()) + " normal triples for " +
                      std::to_string(mesh.triangles.size()) + " triangles");
  }
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  CheckEmbree("rtcNewGeometry(TRIANGLE)");
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
  auto* t = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), mesh.triangles.size()));
  CheckEmbree("rtcSetNewGeometryBuffer");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh.vertices[i][k];
  }
  const uint32_t nv = static_cast<uint32_t>(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (mesh.triangles[i][k] >= nv) {
        rtcReleaseGeometry(g);
        throw core::Error("mesh triangle " + std::to_string(i) + " refers to vertex " +
                          std::to_string(mesh.triangles[i][k]) + " of " + std::to_string(nv));
      }
      t[3 * i + k] = mesh.triangles[i][k];
    }
  }
  rtcCommitGeometry(g);
  CheckEmbree("rtcCommitGeometry(TRIANGLE)");
  return g;
}

// Column-major 3x4 matrix of a transform, as rtcSetGeometryTransform expects.
void ToColumnMajor3x4(const core::Transform& X, float out[12]) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 3; ++r) out[3 * c + r] = static_cast<float>(X.matrix()(r, c));
  }
}

RTCQuaternionDecomposition ToQuaternionDecomposition(const core::Transform& X,
                                                     const Eigen::Quaterniond& q) {
  RTCQuaternionDecomposition qd;
  rtcInitQuaternionDecomposition(&qd);
  rtcQuaternionDecompositionSetQuaternion(&qd, static_cast<float>(q.w()), static_cast<float>(q.x()),
                                          static_cast<float>(q.y()), static_cast<float>(q.z()));
  rtcQuaternionDecompositionSetTranslation(&qd, static_cast<float>(X.translation().x()),
                                           static_cast<float>(X.translation().y()),
                                           static_cast<float>(X.translation().z()));
  return qd;
}

// Throws unless `id` indexes the world's materials.
void CheckMaterial(const std::vector<SemanticClass>& classes, int id, const std::string& owner) {
  if (id < 0 || id >= static_cast<int>(classes.size())) {
    throw core::Error(owner + " has material id " + std::to_string(id) + " but the world has " +
                      std::to_string(classes.size()) + " materials");
  }
}

// The query context of a packet: Embree's coherence hint from the options.
void InitContext(const RayQueryOptions& options, RTCIntersectContext* context) {
  rtcInitIntersectContext(context);
  context->flags = options.coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                                    : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
}

// Embree's own bound on ray origins and directions (FLT_LARGE in its ray.valid(), 1.844e18):
// beyond it, or at NaN, its debug assertion aborts the process.
constexpr float kMaxRayComponent = 1.8e18f;

bool ValidVector(const core::Vec3f& v) {
  return std::abs(v.x()) <= kMaxRayComponent && std::abs(v.y()) <= kMaxRayComponent &&
         std::abs(v.z()) <= kMaxRayComponent;  // false at NaN
}

// A ray Embree accepts; an internal error (std::logic_error: a sensor made it, the input cannot)
// otherwise. ScenarioSession adds the sensor's name.
void CheckRay(const Ray& r) {
  if (ValidVector(r.origin_W) && ValidVector(r.direction_W) && !std::isnan(r.t_near) &&
      !std::isnan(r.t_far) && r.t_near >= 0 && std::isfinite(r.time)) {
    return;
  }
  char text[256];
  std::snprintf(text, sizeof(text),
                "a ray that Embree cannot trace (origin %g %g %g, direction %g %g %g, t %g..%g) "
                "was not traced",
                r.origin_W.x(), r.origin_W.y(), r.origin_W.z(), r.direction_W.x(),
                r.direction_W.y(), r.direction_W.z(), r.t_near, r.t_far);
  throw std::logic_error(text);
}

// rays[0..count) as one Embree packet; the unused lanes repeat rays[0] and are switched off in
// `valid`.
void ToEmbreeRay16(const Ray* rays, int count, int valid[16], RTCRay16* ray) {
  for (int i = 0; i < count; ++i) CheckRay(rays[i]);
  for (int i = 0; i < 16; ++i) {
    const bool on = i < count;
    valid[i] = on ? -1 : 0;
    const Ray& r = rays[on ? i : 0];
    ray->org_x[i] = r.origin_W.x();
    ray->org_y[i] = r.origin_W.y();
    ray->org_z[i] = r.origin_W.z();
    ray->dir_x[i] = r.direction_W.x();
    ray->dir_y[i] = r.direction_W.y();
    ray->dir_z[i] = r.direction_W.z();
    ray->tnear[i] = r.t_near;
    ray->tfar[i] = r.t_far;
    ray->time[i] = r.time;
    ray->mask[i] = 0xFFFFFFFFu;
    ray->id[i] = static_cast<unsigned>(i);
    ray->flags[i] = 0;
  }
}

// The shading normal of triangle `primitive` at Embree's barycentric coordinates (u, v) (the
// hit is (1 - u - v) p0 + u p1 + v p2), unnormalised, in the mesh's frame; zero when the mesh or
// the triangle is flat.
core::Vec3f InterpolatedNormal(const std::vector<std::array<core::Vec3f, 3>>& normals,
                               unsigned primitive, float u, float v) {
  if (normals.empty()) return core::Vec3f::Zero();
  const std::array<core::Vec3f, 3>& n = normals[primitive];
  return (1 - u - v) * n[0] + u * n[1] + v * n[2];
}

}  // namespace

void ToEmbreeRay(const Ray& r, RTCRayHit* rh) {
  CheckRay(r);
  rh->ray.org_x = r.origin_W.x();
  rh->ray.org_y = r.origin_W.y();
  rh->ray.org_z = r.origin_W.z();
  rh->ray.dir_x = r.direction_W.x();
  rh->ray.dir_y = r.direction_W.y();
  rh->ray.dir_z = r.direction_W.z();
  rh->ray.tnear = r.t_near;
  rh->ray.tfar = r.t_far;
  rh->ray.time = r.time;
  rh->ray.mask = 0xFFFFFFFFu;
  rh->ray.id = 0;
  rh->ray.flags = 0;
  rh->hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh->hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

RTCDevice SharedEmbreeDevice() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (d == nullptr) {
      throw core::Error("cannot create the Embree device (error " +
                        std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
    }
    rtcSetDeviceErrorFunction(d, OnEmbreeError, nullptr);
    return d;
  }();
  return device;
}

void CheckEmbree(const char* what) {
  if (t_embree_error.empty()) return;
  std::string message = std::string(what) + ": " + t_embree_error;
  t_embree_error.clear();
  throw core::Error(message);
}

RayScene::RayScene(const World& world) : device_(SharedEmbreeDevice()) {
  rtcRetainDevice(device_);
  try {
    Build(world);
  } catch (...) {
    Release();
    throw;
  }
}

void RayScene::Build(const World& world) {
  for (const Material& m : world.materials.all()) material_class_.push_back(m.semantic_class);

  // All static objects in one high-quality BVH; geomID = index into World::statics.
  static_scene_ = rtcNewScene(device_);
  rtcSetSceneFlags(static_scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(static_scene_, RTC_BUILD_QUALITY_HIGH);
  CheckEmbree("rtcNewScene(static)");
  for (std::size_t i = 0; i < world.statics.size(); ++i) {
    const StaticObject& s = world.statics[i];
    CheckMaterial(material_class_, s.material, "static object '" + s.name + "'");
    statics_.push_back({s.material, s.instance_id, s.mesh.normals});
    if (s.mesh.triangles.empty()) continue;
    RTCGeometry g = NewTriangleGeometry(device_, s.mesh);
    rtcAttachGeometryByID(static_scene_, g, static_cast<unsigned>(i));
    rtcReleaseGeometry(g);
    CheckEmbree("rtcAttachGeometryByID(static)");
    triangle_count_ += s.mesh.triangles.size();
  }
  rtcCommitScene(static_scene_);
  CheckEmbree("rtcCommitScene(static)");

  // The top scene: the static scene as instance 0, then one instance per actor part.
  top_ = rtcNewScene(device_);
  rtcSetSceneFlags(top_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(top_, RTC_BUILD_QUALITY_LOW);
  CheckEmbree("rtcNewScene(top)");
  {
    RTCGeometry inst = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, static_scene_);
    float identity[12];
    ToColumnMajor3x4(core::Transform::Identity(), identity);
    rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, identity);
    rtcCommitGeometry(inst);
    rtcAttachGeometryByID(top_, inst, 0);
    rtcReleaseGeometry(inst);
    CheckEmbree("static instance");
  }
  AddActors(world);
  Commit();
}

void RayScene::AddActors(const World& world) {
  part_index_.resize(world.actors.size());
  for (std::size_t a = 0; a < world.actors.size(); ++a) {
    const Actor& actor = world.actors[a];
    for (std::size_t p = 0; p < actor.parts.size(); ++p) {
      const ActorPart& part = actor.parts[p];
      CheckMaterial(material_class_, part.material,
                    "actor '" + actor.name + "' part '" + part.name + "'");
      // Registered before any Embree object is made, so that Release() frees it on errors.
      const unsigned geom_id = static_cast<unsigned>(parts_.size() + 1);
      part_index_[a].push_back(static_cast<int>(parts_.size()));
      parts_.emplace_back();
      PartInfo& info = parts_.back();
      info.actor = static_cast<int>(a);
      info.part = static_cast<int>(p);
      info.material = part.material;
      info.instance_id = actor.instance_id;
      if (part.mesh.triangles.empty()) continue;
      info.scene = rtcNewScene(device_);
      rtcSetSceneFlags(info.scene, RTC_SCENE_FLAG_ROBUST);
      rtcSetSceneBuildQuality(info.scene, RTC_BUILD_QUALITY_HIGH);
      RTCGeometry g = NewTriangleGeometry(device_, part.mesh);
      rtcAttachGeometryByID(info.scene, g, 0);
      rtcReleaseGeometry(g);
      rtcCommitScene(info.scene);
      CheckEmbree("part scene");
      info.instance = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
      rtcSetGeometryInstancedScene(info.instance, info.scene);
      float identity[12];
      ToColumnMajor3x4(core::Transform::Identity(), identity);
      rtcSetGeometryTransform(info.instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, identity);
      rtcCommitGeometry(info.instance);
      rtcAttachGeometryByID(top_, info.instance, geom_id);
      CheckEmbree("part instance");
      info.triangles = part.mesh.triangles.size();
      info.normals = part.mesh.normals;
      triangle_count_ += info.triangles;
    }
  }
}

void RayScene::ReleaseActors() {
  for (std::size_t k = 0; k < parts_.size(); ++k) {
    PartInfo& p = parts_[k];
    if (p.instance != nullptr) {
      rtcDetachGeometry(top_, static_cast<unsigned>(k + 1));
      rtcReleaseGeometry(p.instance);
    }
    if (p.scene != nullptr) rtcReleaseScene(p.scene);
    triangle_count_ -= p.triangles;
  }
  parts_.clear();
  part_index_.clear();
}

void RayScene::ReplaceActors(const World& world) {
  TOFIR_CHECK(world.materials.all().size() == material_class_.size());
  ReleaseActors();
  AddActors(world);
  Commit();
}

RayScene::~RayScene() { Release(); }

void RayScene::Release() {
  for (PartInfo& p : parts_) {
    if (p.instance != nullptr) rtcReleaseGeometry(p.instance);
    if (p.scene != nullptr) rtcReleaseScene(p.scene);
  }
  parts_.clear();
  if (top_ != nullptr) rtcReleaseScene(top_);
  if (static_scene_ != nullptr) rtcReleaseScene(static_scene_);
  top_ = nullptr;
  static_scene_ = nullptr;
  rtcReleaseDevice(device_);
  // Errors during tear-down have nowhere to go; drop them so they do not surface elsewhere.
  t_embree_error.clear();
}

void RayScene::Commit() {
  rtcCommitScene(top_);
  CheckEmbree("rtcCommitScene(top)");
}

void RayScene::SetPose(const WorldPose& t0, const WorldPose* t1) {
  auto check_shape = [&](const WorldPose& pose, const char* which) {
    bool ok = pose.X_WP.size() == part_index_.size();
    for (std::size_t a = 0; ok && a < part_index_.size(); ++a) {
      ok = pose.X_WP[a].size() == part_index_[a].size();
    }
    if (!ok) {
      throw core::Error(std::string("RayScene::SetPose: the ") + which +
                        " pose does not have one transform per actor part of the world");
    }
  };
  check_shape(t0, "first");
  if (t1 != nullptr) check_shape(*t1, "second");

  motion_blur_ = t1 != nullptr;
  for (std::size_t a = 0; a < part_index_.size(); ++a) {
    for (std::size_t p = 0; p < part_index_[a].size(); ++p) {
      PartInfo& info = parts_[part_index_[a][p]];
      const core::Transform& X0 = t0.X_WP[a][p];
      info.X_WP0 = X0;
      info.q_WP0 = Eigen::Quaterniond(X0.linear());
      info.q_WP1 = info.q_WP0;
      if (info.instance == nullptr && !motion_blur_) continue;
      if (!motion_blur_) {
        float xfm[12];
        ToColumnMajor3x4(X0, xfm);
        rtcSetGeometryTimeStepCount(info.instance, 1);
        rtcSetGeometryTransform(info.instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
      } else {
        // Two time steps. A part that turns by more than kMatrixBlurMaxTurn_rad gets quaternion
        // steps: Embree slerps the rotation and lerps the translation, so it stays rigid at every
        // ray.time. Smaller turns (every part within a ToF bucket) get the two matrices, which
        // Embree blends linearly: rigid to within theta^2 / 8 of the distance from the part's
        // origin (3e-4 at 0.05 rad), and the top scene's commit takes a fifth of the time (70
        // quaternion instances: 0.7 ms). Take the shorter arc between the rotations.
        const core::Transform& X1 = t1->X_WP[a][p];
        info.q_WP1 = Eigen::Quaterniond(X1.linear());
        if (info.q_WP0.dot(info.q_WP1) < 0) info.q_WP1.coeffs() = -info.q_WP1.coeffs();
        if (info.instance == nullptr) continue;
        rtcSetGeometryTimeStepCount(info.instance, 2);
        if (info.q_WP0.angularDistance(info.q_WP1) <= kMatrixBlurMaxTurn_rad) {
          float xfm0[12], xfm1[12];
          ToColumnMajor3x4(X0, xfm0);
          ToColumnMajor3x4(X1, xfm1);
          rtcSetGeometryTransform(info.instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm0);
          rtcSetGeometryTransform(info.instance, 1, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm1);
        } else {
          const RTCQuaternionDecomposition qd0 = ToQuaternionDecomposition(X0, info.q_WP0);
          const RTCQuaternionDecomposition qd1 = ToQuaternionDecomposition(X1, info.q_WP1);
          rtcSetGeometryTransformQuaternion(info.instance, 0, &qd0);
          rtcSetGeometryTransformQuaternion(info.instance, 1, &qd1);
        }
      }
      rtcCommitGeometry(info.instance);
      CheckEmbree("RayScene::SetPose");
    }
  }
  Commit();
}

core::Vec3f RayScene::PartNormalToWorld(const PartInfo& p, const core::Vec3f& n_P,
                                        float time) const {
  if (!motion_blur_ || time <= 0.0f) return p.X_WP0.linear().cast<float>() * n_P;
  return (p.q_WP0.slerp(std::min(time, 1.0f), p.q_WP1).cast<float>() * n_P);
}

void RayScene::Finish(const RTCRayHit& raw, float time, RayHit* hit) const {
  *hit = RayHit();
  if (raw.hit.geomID == RTC_INVALID_GEOMETRY_ID) return;
  hit->distance_m = raw.ray.tfar;
  hit->primitive = raw.hit.primID;
  const core::Vec3f ng(raw.hit.Ng_x, raw.hit.Ng_y, raw.hit.Ng_z);
  const unsigned inst = raw.hit.instID[0];
  core::Vec3f n_W, ns_W;
  if (inst == 0 || inst == RTC_INVALID_GEOMETRY_ID) {
    // A static triangle: the static instance is the identity.
    const StaticInfo& s = statics_[raw.hit.geomID];
    hit->material = s.material;
    hit->instance_id = s.instance_id;
    hit->static_index = static_cast<int>(raw.hit.geomID);
    n_W = ng;
    ns_W = InterpolatedNormal(s.normals, raw.hit.primID, raw.hit.u, raw.hit.v);
  } else {
    // Ng comes back in the part's frame; rotate it into the world at the ray's time.
    const PartInfo& p = parts_[inst - 1];
    hit->material = p.material;
    hit->instance_id = p.instance_id;
    hit->actor = p.actor;
    hit->part = p.part;
    n_W = PartNormalToWorld(p, ng, time);
    ns_W = InterpolatedNormal(p.normals, raw.hit.primID, raw.hit.u, raw.hit.v);
    if (ns_W != core::Vec3f::Zero()) ns_W = PartNormalToWorld(p, ns_W, time);
  }
  const float len = n_W.norm();
  hit->normal_W = len > 0 ? core::Vec3f(n_W / len) : n_W;
  // Kept on the geometric normal's side (a mesh's corner normals point outside).
  const float len_s = ns_W.norm();
  hit->shading_normal_W = len_s > 0 ? core::Vec3f(ns_W / len_s) : hit->normal_W;
  if (hit->shading_normal_W.dot(hit->normal_W) < 0) hit->shading_normal_W *= -1.0f;
  hit->semantic_class = material_class_[hit->material];
}

void RayScene::DecodeHit(const RTCRayHit& raw, RayHit* hit) const {
  Finish(raw, raw.ray.time, hit);
}

RayHit RayScene::Intersect(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  ToEmbreeRay(ray, &rh);
  rtcIntersect1(top_, &context, &rh);
  RayHit hit;
  Finish(rh, ray.time, &hit);
  return hit;
}

void RayScene::Intersect16(const Ray* rays, int count, RayHit* hits,
                           const RayQueryOptions& options) const {
  TOFIR_CHECK(count >= 0 && count <= 16);
  if (count == 0) return;
  // With motion blur, Embree 3.13.5's coherent packet kernel was seen to miss a wall that
  // rtcIntersect1 hits (ToF corner tiles of a moving camera, not reduced to a small repro), so
  // motion-blurred poses always take the incoherent kernel.
  RTCIntersectContext context;
  InitContext(RayQueryOptions{options.coherent && !motion_blur_}, &context);
  alignas(64) int valid[16];
  alignas(64) RTCRayHit16 rh;
  ToEmbreeRay16(rays, count, valid, &rh.ray);
  for (int i = 0; i < 16; ++i) {
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect16(valid, top_, &context, &rh);
  for (int i = 0; i < count; ++i) {
    RTCRayHit one;
    one.ray.tfar = rh.ray.tfar[i];
    one.ray.time = rh.ray.time[i];
    one.hit.Ng_x = rh.hit.Ng_x[i];
    one.hit.Ng_y = rh.hit.Ng_y[i];
    one.hit.Ng_z = rh.hit.Ng_z[i];
    one.hit.u = rh.hit.u[i];
    one.hit.v = rh.hit.v[i];
    one.hit.primID = rh.hit.primID[i];
    one.hit.geomID = rh.hit.geomID[i];
    one.hit.instID[0] = rh.hit.instID[0][i];
    Finish(one, rays[i].time, &hits[i]);
  }
}

bool RayScene::IntersectSameTriangle(const RayHit& of, const Ray& ray, RayHit* hit) const {
  if (!of.Hit() || motion_blur_) return false;
  RTCGeometry g = nullptr;
  core::Transform X_WO = core::Transform::Identity();
  unsigned inst = 0;
  if (of.static_index >= 0) {
    g = rtcGetGeometry(static_scene_, static_cast<unsigned>(of.static_index));
  } else {
    const int k = part_index_[of.actor][of.part];
    if (parts_[k].scene == nullptr) return false;
    g = rtcGetGeometry(parts_[k].scene, 0);
    X_WO = parts_[k].X_WP0;
    inst = static_cast<unsigned>(k + 1);
  }
  const auto* v = static_cast<const float*>(rtcGetGeometryBufferData(g, RTC_BUFFER_TYPE_VERTEX, 0));
  const auto* t =
      static_cast<const uint32_t*>(rtcGetGeometryBufferData(g, RTC_BUFFER_TYPE_INDEX, 0));
  CheckEmbree("RayScene::IntersectSameTriangle");
  core::Vec3 p[3];
  for (int c = 0; c < 3; ++c) {
    const float* q =
        v + 3 * static_cast<std::size_t>(t[3 * static_cast<std::size_t>(of.primitive) + c]);
    p[c] = core::Vec3(q[0], q[1], q[2]);
  }
  // In the object's frame.
  const core::Vec3 o = X_WO.inverse() * ray.origin_W.cast<double>();
  const core::Vec3 d = X_WO.linear().transpose() * ray.direction_W.cast<double>();
  double distance, u, w;
  if (!core::IntersectLineTriangle(o, d, p[0], p[1], p[2], 1e-300, &distance, &u, &w) ||
      distance < ray.t_near || distance > ray.t_far) {
    return false;
  }
  RTCRayHit raw;
  ToEmbreeRay(ray, &raw);
  raw.ray.tfar = static_cast<float>(distance);
  const core::Vec3f ng = (p[1] - p[0]).cross(p[2] - p[0]).cast<float>();  // Embree's Ng
  raw.hit.Ng_x = ng.x();
  raw.hit.Ng_y = ng.y();
  raw.hit.Ng_z = ng.z();
  raw.hit.u = static_cast<float>(u);
  raw.hit.v = static_cast<float>(w);
  raw.hit.primID = of.primitive;
  raw.hit.geomID = of.static_index >= 0 ? static_cast<unsigned>(of.static_index) : 0;
  raw.hit.instID[0] = inst;
  Finish(raw, ray.time, hit);
  return true;
}

bool RayScene::Occluded(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  ToEmbreeRay(ray, &rh);
  rtcOccluded1(top_, &context, &rh.ray);
  // Embree marks an occluded ray by setting tfar to -inf.
  return rh.ray.tfar < 0;
}

void RayScene::Occluded16(const Ray* rays, int count, bool* occluded,
                          const RayQueryOptions& options) const {
  TOFIR_CHECK(count >= 0 && count <= 16);
  if (count == 0) return;
  // Always the incoherent kernel: Embree 3.13.5's coherent rtcOccluded16 does not return on
  // some packets (RaySceneTest.OccludedPacketThatHangsCoherentEmbree).
  static_cast<void>(options);
  RTCIntersectContext context;
  InitContext(RayQueryOptions{false}, &context);
  alignas(64) int valid[16];
  alignas(64) RTCRay16 ray;
  ToEmbreeRay16(rays, count, valid, &ray);
  rtcOccluded16(valid, top_, &context, &ray);
  for (int i = 0; i < count; ++i) occluded[i] = ray.tfar[i] < 0;
}

void RayScene::IntersectBatch(const Ray* rays, std::size_t n, RayHit* hits, int threads,
                              const RayQueryOptions& options) const {
  // Rays are traced in packets of 16 consecutive rays, packet k = rays [16k, 16k + 16): which rays
  // share a packet (and so how Embree breaks ties between equal distances) never depends on
  // the thread count.
  const int64_t packets = (static_cast<int64_t>(n) + 15) / 16;
  core::ParallelFor(packets, 64, threads, [&](int64_t begin, int64_t end) {
    for (int64_t k = begin; k < end; ++k) {
      const int64_t i = 16 * k;
      const int count = static_cast<int>(std::min<int64_t>(16, static_cast<int64_t>(n) - i));
      Intersect16(rays + i, count, hits + i, options);
    }
  });
}

}  // namespace tofir::scenes
