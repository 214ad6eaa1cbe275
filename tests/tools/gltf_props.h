// The glTF props that ship in assets/props/, built from mesh primitives. The same builders run
// in tofir_make_gltf_props (which writes the files) and in the tests (which check that the
// files in assets/props/ are what the builders make). docs/gltf.md tells how to regenerate them.
#pragma once

#include <string>
#include <vector>

#include "scenes/world/world.h"

namespace tofir::testing {

struct GltfProp {
  std::string file_name;  // e.g. "toolbox.glb", written into assets/props/
  // The prop as a world of static objects in the prop frame: x forward, z up, origin on the
  // floor under the prop's centre; its own materials, named "<prop>_<what>".
  scenes::World world;
};

// A steel toolbox (about 0.51 m x 0.24 m x 0.30 m) with red paint, a bare-steel handle and latches.
GltfProp MakeToolboxProp();
// A drill stand as set up at a drill site: base plate, mast, braces, feed handle and a warm
// drill motor (45 C).
GltfProp MakeDrillStandProp();
std::vector<GltfProp> AllGltfProps();

}  // namespace tofir::testing
