// Headless rendering with MuJoCo's OpenGL renderer into an OSMesa (software GL) context: the
// previews of docs/architecture.md and the OpenGL depth buffer that cross-checks the Embree
// ground-truth camera. No display is needed.
//
// One OffscreenRenderer owns one OSMesa context and one mjrContext for one model; OpenGL
// contexts are per thread, so use a renderer from the thread that made it.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "core/image.h"

typedef struct osmesa_context* OSMesaContext;

namespace tofir::sim {

struct RenderedImage {
  core::ImageU8 rgb;          // colour (H x W x 3), top row first
  core::ImageF depth_m;       // z-depth along the camera's viewing axis in m (H x W), top row
                              // first; NaN where nothing was drawn (depth buffer at the far plane)
  core::ImageF window_depth;  // the raw depth buffer in [0, 1] (H x W), top row first
  double znear_m = 0;         // clip planes used by the projection
  double zfar_m = 0;
};

// What a render adds to the model's own geoms: marker geoms (mjv_initGeom), which geom groups to
// draw, and a text label in the top-left corner.
struct RenderExtras {
  std::vector<mjvGeom> geoms;
  std::vector<int> hidden_groups;  // geom groups not drawn
  std::string label;
};

class OffscreenRenderer {
 public:
  // width x height must fit MuJoCo's offscreen buffer (mjModel::vis.global.offwidth/offheight,
  // set by MjcfVisual); core::Error otherwise or when OSMesa cannot create a context.
  OffscreenRenderer(const mjModel* model, int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Renders the model's camera `camera_id` (mjModel camera index) for `data`, whose kinematics
  // must be current (mj_forward or mj_kinematics).
  void RenderCamera(mjData* data, int camera_id, RenderedImage* out);
  // Renders from a free or tracking camera.
  void Render(mjData* data, const mjvCamera& camera, RenderedImage* out,
              const RenderExtras* extras = nullptr);

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void MakeCurrent();

  const mjModel* model_;
  int width_, height_;
  OSMesaContext osmesa_ = nullptr;
  std::vector<unsigned char> osmesa_buffer_;  // the default framebuffer OSMesa draws into
  mjvScene scene_;
  mjvOption option_;
  mjrContext context_;
};

}  // namespace tofir::sim
