#include "eval/studies/thermal_scenes.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/rng.h"
#include "eval/dataset/dataset_manifest.h"
#include "eval/run/scenario_session.h"

namespace tofir::eval {
namespace {

constexpr const char* kPosesTunnel[] = {"standing",  "walking", "walking",    "standing",
                                        "crouching", "bending", "arms_raised"};
constexpr const char* kPosesOffice[] = {"standing", "walking", "sitting", "walking", "bending"};
constexpr const char* kClothingTunnel[] = {"overalls", "reflective_vest", "overalls", "coat"};
constexpr const char* kClothingOffice[] = {"office", "office", "office", "coat"};

std::string Vec(double x, double y, double z) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "[%.3f, %.3f, %.3f]", x, y, z);
  return buf;
}

}  // namespace

core::Scenario MakeThermalScene(const ThermalSceneOptions& o) {
  core::Rng rng(o.world_seed, core::Stream::kDataset, o.office ? 2 : 1);
  // Deep-mine drifts: dry-bulb air 27-31 C over rock held at 20-26.5 C by ventilation (the
  // paper's setting; rock follows the wet-bulb temperature); offices at 22-26 C.
  const double air =
      o.air_temperature_c.value_or(o.office ? rng.Uniform(22, 26) : rng.Uniform(27, 31));
  std::string y = "name: " + std::string(o.office ? "office" : "tunnel") + "_w" +
                  std::to_string(o.world_seed) + "\nseed: " + std::to_string(o.world_seed) +
                  "\nduration_s: 20\nworld:\n";
  // The camera looks along +x from x0; people stand between x0 + 4 and x0 + x_far.
  double x0 = 1.0, x_far = 25.0, half_width = 2.0, cam_z = 1.8;
  if (o.office) {
    const double sx = rng.Uniform(12, 18), sy = rng.Uniform(8, 12);
    y += "  type: office\n  size_m: " + Vec(sx, sy, 3.0) +
         "\n  desks: " + std::to_string(3 + rng.Below(6)) + "\n";
    x0 = 0.5;
    x_far = sx - 1.5;
    half_width = 0.5 * sy - 0.8;
    cam_z = 1.2;
  } else {
    const double rock = o.rock_temperature_c.value_or(rng.Uniform(20, 26.5));
    char buf[512];
    std::snprintf(buf, sizeof(buf),
                  "  type: mine_tunnel\n  length_m: 45\n  width_m: %.2f\n  height_m: 4\n"
                  "  mesh_resolution_m: 0.12\n  rock_temperature_c: %.2f\n"
                  "  support_spacing_m: %d\n  lamp_spacing_m: 12\n  cubby_spacing_m: 0\n"
                  "  muck_piles: %d\n  parked_machines: %d\n",
                  rng.Uniform(4.5, 6), rock, 8 + static_cast<int>(rng.Below(8)),
                  static_cast<int>(rng.Below(3)), static_cast<int>(rng.Below(2)));
    y += buf;
    half_width = 1.6;
  }
  char air_line[64];
  std::snprintf(air_line, sizeof(air_line), "  air_temperature_c: %.2f\n", air);
  y += air_line;
  if (o.mist_visibility_m) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "media:\n  - type: mist\n    visibility_m: %.2f\n",
                  *o.mist_visibility_m);
    y += buf;
  }
  // People: 2-5, a third of them walking next to a neighbour (a group in the image).
  const int people = 2 + static_cast<int>(rng.Below(4));
  y += "people:\n";
  double prev_x = 0, prev_y = 0;
  for (int i = 0; i < people; ++i) {
    const bool pair = i > 0 && rng.Uniform() < 0.3;
    const double px = pair ? prev_x + rng.Uniform(-0.4, 0.4) : x0 + rng.Uniform(4.0, x_far - x0);
    const double max_y = std::min(half_width, 0.2 * (px - x0));
    const double py = pair ? prev_y + rng.Uniform(0.5, 0.9) : rng.Uniform(-max_y, max_y);
    prev_x = px;
    prev_y = py;
    const char* pose = o.office ? kPosesOffice[rng.Below(5)] : kPosesTunnel[rng.Below(7)];
    const char* clothing = o.office ? kClothingOffice[rng.Below(4)] : kClothingTunnel[rng.Below(4)];
    y += "  - name: p" + std::to_string(i) + "\n    start_m: " + Vec(px, py, 0) +
         "\n    pose: " + pose + "\n    clothing: " + clothing;
    char buf[160];
    std::snprintf(buf, sizeof(buf), "\n    height_m: %.2f\n    heading_deg: %.1f\n",
                  rng.Uniform(1.55, 1.95), rng.Uniform(-180, 180));
    y += buf;
    if (std::string(pose) == "walking") {
      const double wx = x0 + rng.Uniform(4.0, x_far - x0);
      const double wy = rng.Uniform(-std::min(half_width, 0.2 * (wx - x0)),
                                    std::min(half_width, 0.2 * (wx - x0)));
      std::snprintf(buf, sizeof(buf), "    waypoints_m:\n      - %s\n    speed_mps: %.2f\n",
                    Vec(wx, wy, 0).c_str(), rng.Uniform(0.6, 1.5));
      y += buf;
      if (!o.office && rng.Uniform() < 0.25) y += "    carrying: tripod\n";
    }
    if (!o.office)
      y += std::string("    hard_hat: ") + (rng.Uniform() < 0.7 ? "true" : "false") + "\n";
  }
  y += "rig:\n  mount: world\n  pose_m: " + Vec(x0, 0, cam_z) + "\n  rpy_deg: [0, 4, 0]\n" +
       "  sensors:\n    - name: thermal\n      model: flir_a300\n";
  if (o.relative) y += "      output_mode: relative\n";
  return core::LoadScenarioString(y, std::string(o.office ? "office" : "tunnel") + "_w" +
                                         std::to_string(o.world_seed) + ".yaml");
}

int WriteThermalSceneDataset(const std::string& out_dir, int worlds, int frames_per_world,
                             uint64_t first_seed, int threads) {
  int frame = 0;
  for (int w = 0; w < worlds; ++w) {
    ThermalSceneOptions options;
    options.office = w % 2 == 1;
    options.world_seed = first_seed + w;
    ScenarioSession session(MakeThermalScene(options));
    for (int k = 0; k < frames_per_world; ++k, ++frame) {
      const std::string dir = (std::filesystem::path(out_dir) / FrameDirName(frame)).string();
      std::filesystem::create_directories(std::filesystem::path(dir).parent_path());
      session.WriteFrame(k * kThermalSceneFrameStep_s, frame, dir, threads);
    }
  }
  return frame;
}

}  // namespace tofir::eval
