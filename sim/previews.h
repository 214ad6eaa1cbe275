// Previews for people to look at (docs/architecture.md): a chase view behind the vehicle, a
// top view and a visible-light view from the rig, rendered headless by MuJoCo's renderer into an
// OSMesa context from a recorded pose (so any time of a PoseTrack can be shown). The collision
// proxies are drawn (walls, boxes, capsules; the roof is hidden), with marks: the vehicle's path
// so far (green line), each person (a ball over the head in the chase and top views: cyan, red
// once hit), and every collision so far (a red ball at the contact point).
#pragma once

#include <string>
#include <vector>

#include "core/image.h"
#include "core/math.h"
#include "scenes/world/world.h"
#include "sim/offscreen_renderer.h"
#include "sim/sim_model.h"

namespace tofir::sim {

enum class PreviewView { kChase, kTop, kRig };
const char* PreviewViewName(PreviewView view);

struct PreviewMarks {
  std::vector<core::Vec3> vehicle_path_m;  // points driven through, world frame
  std::vector<core::Vec3> collisions_m;    // contact points so far
  std::vector<int> hit_actors;             // actors hit so far
};

class PreviewRenderer {
 public:
  // `model` must outlive the renderer. Sizes up to 1280 x 720.
  PreviewRenderer(const SimModel& model, const scenes::World& world, int width, int height);
  ~PreviewRenderer();

  // The views this model has (the rig view needs a rig on the vehicle).
  std::vector<PreviewView> views() const;
  // Renders one view of a recorded pose.
  core::ImageU8 Render(const scenes::WorldPose& pose, const PreviewMarks& marks, PreviewView view);

 private:
  void SetPose(const scenes::WorldPose& pose);

  const SimModel& model_;
  std::vector<scenes::ActorKind> actor_kinds_;
  DataPtr data_;
  OffscreenRenderer renderer_;
};

}  // namespace tofir::sim
