// The Embree ray scene of a World (docs/architecture.md): all static geometry in one BVH, one
// instance per rigid actor part whose transform is set per exposure, and optional two-step
// motion blur so that `Ray::time` in [0, 1] moves each part between two poses.
//
// Layout of the Embree scenes:
//   top scene (RTC_BUILD_QUALITY_LOW, rebuilt on every SetPose: one instance per actor part)
//     geomID 0        -> instance (identity) of the static scene
//     geomID 1 + k    -> instance of part scene k (actor-major, part-minor order)
//   static scene (RTC_BUILD_QUALITY_HIGH, robust, built once): geomID i = World::statics[i]
//   part scene k (RTC_BUILD_QUALITY_HIGH, robust, built once): geomID 0 = the part's mesh
// Keeping the static geometry in its own instanced scene means a pose update rebuilds only the
// small top-level BVH, never the millions of tunnel triangles (the extra instance level costs
// about 7 % of packet throughput in the 200 m tunnel). Every scene is RTC_SCENE_FLAG_ROBUST
// (watertight: no ray slips between the triangles of a closed drift; about 10 % slower); with
// it, HIGH quality builds as fast as MEDIUM and traces as fast.
//
// Coherent camera rays go through Intersect16 (rtcIntersect16 with the coherent flag): in the
// tunnel it is 2-3x faster than rtcIntersect1 on the same rays (bench/ray_bench.cc).
// Shadow rays that need only "blocked or not" go through Occluded16 (rtcOccluded16, any hit).
//
// Thread safety: queries are const and may run concurrently; SetPose must not overlap queries.
#pragma once

#include <embree3/rtcore.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/math.h"
#include "scenes/world/material.h"
#include "scenes/world/world.h"

namespace tofir::scenes {

// One ray in the world frame. `direction_W` should be unit length so that distances are metres.
struct Ray {
  core::Vec3f origin_W = core::Vec3f::Zero();
  core::Vec3f direction_W = core::Vec3f::UnitZ();
  float t_near = 0.0f;                                   // m
  float t_far = std::numeric_limits<float>::infinity();  // m
  float time = 0.0f;  // in [0, 1]: 0 = first pose of SetPose, 1 = second (motion blur)
};

// What a ray hit. When nothing was hit within [t_near, t_far], `distance_m` is +inf, ids are -1
// or kNoInstance and the class is kNone.
struct RayHit {
  float distance_m = std::numeric_limits<float>::infinity();  // along the ray, m
  core::Vec3f normal_W =
      core::Vec3f::Zero();  // unit geometric normal, world frame; points to
                            // the side from which the triangle's vertices
                            // are counter-clockwise (outside, for
                            // scenes/world/mesh.h shapes); not flipped to the ray
  // Unit shading normal, world frame: on a mesh with normals (TriangleMesh::normals) the corner
  // normals of the hit triangle interpolated at the hit's barycentric coordinates and
  // normalised, on the side of normal_W, not flipped to the ray; normal_W exactly on flat
  // triangles and meshes. Geometric outputs (depth, ToF, Kinect, ground truth) use normal_W.
  core::Vec3f shading_normal_W = core::Vec3f::Zero();
  int material = -1;                   // index into World::materials
  uint16_t instance_id = kNoInstance;  // StaticObject::instance_id or Actor::instance_id
  int static_index = -1;               // index into World::statics, -1 for actors
  int actor = -1;                      // index into World::actors, -1 for statics
  int part = -1;                       // index into Actor::parts, -1 for statics
  SemanticClass semantic_class = SemanticClass::kNone;  // from the material
  uint32_t primitive = 0;                               // triangle index within its mesh

  bool Hit() const { return distance_m < std::numeric_limits<float>::infinity(); }
};

struct RayQueryOptions {
  // Hint to Embree that the rays of a batch are coherent (neighbouring camera pixels); ignored
  // while the scene is posed with motion blur (ray_scene.cc).
  bool coherent = true;
};

class RayScene {
 public:
  // Copies the geometry of `world` into Embree (the World need not outlive the RayScene).
  // Actor parts start at the identity pose; call SetPose before querying a world with actors.
  explicit RayScene(const World& world);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // Places every actor part for one exposure. With t1, each part moves from its t0 pose
  // (Ray::time = 0) to its t1 pose (Ray::time = 1), interpolated by Embree (rotation by slerp,
  // translation linearly). Poses must have one transform per actor part (core::Error if not).
  void SetPose(const WorldPose& t0, const WorldPose* t1 = nullptr);

  // The nearest hit of one ray.
  RayHit Intersect(const Ray& ray) const;
  // Nearest hits of n rays, on `threads` threads (<= 0: all cores) in fixed chunks: the result
  // of every ray is independent of the thread count.
  void IntersectBatch(const Ray* rays, std::size_t n, RayHit* hits, int threads,
                      const RayQueryOptions& options = {}) const;
  // Nearest hits of up to 16 rays traced as one Embree packet (rtcIntersect16); `count` rays are
  // read from rays[0..count).
  void Intersect16(const Ray* rays, int count, RayHit* hits,
                   const RayQueryOptions& options = {}) const;
  // The hit of `ray` on the triangle that `of` hit (same object and primitive) as Intersect
  // would report it were nothing else in the way, without a BVH query (for samples known to
  // land on one triangle); false when the ray misses that triangle or its [t_near, t_far], when
  // `of` is no hit, or while the scene is posed with motion blur. Equal to Intersect's hit up to
  // rounding (about 1e-6 relative).
  bool IntersectSameTriangle(const RayHit& of, const Ray& ray, RayHit* hit) const;
  // Occlusion (any-hit) queries: true when the ray hits anything within [t_near, t_far] at its
  // `time`, i.e. when Intersect reports a hit (up to rounding at t_far), but Embree stops at the
  // first hit found (cheaper than the nearest hit; for shadow rays). Occluded16 traces up to 16
  // rays as one packet (rtcOccluded16), writing occluded[0..count). It always uses Embree's
  // incoherent kernel, whatever `options` say: the coherent one of Embree 3.13.5 does not return
  // on some packets (a test keeps one); the options stay for when that is fixed.
  bool Occluded(const Ray& ray) const;
  void Occluded16(const Ray* rays, int count, bool* occluded,
                  const RayQueryOptions& options = {}) const;

  // Replaces the actors (people, vehicle, props) by those of `world`, keeping the static BVH:
  // `world` must have the statics and materials this scene was built from. Rebuilding only the
  // actors is what lets a dataset vary its people per frame in one world (eval/dataset_*.h).
  // Call SetPose before the next query.
  void ReplaceActors(const World& world);

  // True when the last SetPose had two time steps.
  bool motion_blur() const { return motion_blur_; }
  std::size_t triangle_count() const { return triangle_count_; }

  // The committed top-level Embree scene and its device, for bare-Embree baselines (bench/) and
  // for code that needs Embree features this class does not wrap. Valid until destruction or
  // the next SetPose.
  RTCScene embree_scene() const { return top_; }
  RTCDevice embree_device() const { return device_; }

  // Fills a RayHit from a raw Embree result (ray.tfar and hit as rtcIntersect1 left them).
  void DecodeHit(const RTCRayHit& raw, RayHit* hit) const;

 private:
  // What an instance (geomID in the top scene) stands for.
  struct PartInfo {
    int actor = -1;
    int part = -1;
    int material = -1;
    uint16_t instance_id = kNoInstance;
    RTCScene scene = nullptr;                         // the part's own scene
    RTCGeometry instance = nullptr;                   // its instance in the top scene
    std::size_t triangles = 0;                        // of the part's mesh
    std::vector<std::array<core::Vec3f, 3>> normals;  // the mesh's shading normals, part frame
    // Pose at time 0, and the rotations at time 0 and 1 (motion blur only), for turning hit
    // normals into the world; q_WP1 is on the same hemisphere as q_WP0, as given to Embree.
    core::Transform X_WP0 = core::Transform::Identity();
    Eigen::Quaterniond q_WP0 = Eigen::Quaterniond::Identity();
    Eigen::Quaterniond q_WP1 = Eigen::Quaterniond::Identity();
  };
  struct StaticInfo {
    int material = -1;
    uint16_t instance_id = kNoInstance;
    std::vector<std::array<core::Vec3f, 3>> normals;  // the mesh's shading normals
  };

  void Build(const World& world);
  void AddActors(const World& world);  // instances geomID 1.. of the top scene
  void ReleaseActors();
  void Release();
  void Commit();
  core::Vec3f PartNormalToWorld(const PartInfo& p, const core::Vec3f& n_P, float time) const;
  void Finish(const RTCRayHit& raw, float time, RayHit* hit) const;

  RTCDevice device_ = nullptr;
  RTCScene top_ = nullptr;
  RTCScene static_scene_ = nullptr;
  std::vector<StaticInfo> statics_;            // [geomID in static scene]
  std::vector<PartInfo> parts_;                // [geomID in top scene - 1]
  std::vector<std::vector<int>> part_index_;   // [actor][part] -> index into parts_
  std::vector<SemanticClass> material_class_;  // [material id]
  std::size_t triangle_count_ = 0;
  bool motion_blur_ = false;
};

// A ray as Embree's single-ray input (nothing hit yet, all mask bits set), for code that calls
// rtcIntersect1 on embree_scene() directly.
void ToEmbreeRay(const Ray& ray, RTCRayHit* rh);

// The process-wide Embree device (created on first use, error callback installed). Embree
// errors raised by any call on it are rethrown as core::Error by CheckEmbree().
RTCDevice SharedEmbreeDevice();
// Throws core::Error when an Embree call on this thread has reported an error since the last
// check; `what` names the operation in the message.
void CheckEmbree(const char* what);

}  // namespace tofir::scenes
