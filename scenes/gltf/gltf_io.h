// glTF 2.0 export of a posed World and import of props (docs/architecture.md; docs/gltf.md has
// the file layout, the extras schema and the import rules).
//
// Frames: glTF is Y-up with +Z the front of an asset; tofir is Z-up with +X forward. Export puts
// the whole world under one root node whose rotation maps tofir axes onto glTF axes
// (x_gltf = y, y_gltf = z, z_gltf = x); import applies the file's scene graph and then the
// inverse map, so export -> import gives back tofir coordinates and a prop authored in a glTF
// tool, front along +Z and up along +Y, arrives facing +x with z up.
//
// Sensor properties travel in the `extras` of each glTF material:
//
//   key               | type   | range                             | Material member
//   reflectance_nir   | number | [0, 1]                            | reflectance_nir
//   emissivity        | number | [0, 1]                            | emissivity
//   specularity_lwir  | number | [0, 1]                            | specularity_lwir
//   temperature_source| string | fixed, air, rock, skin, clothing  | temperature_source
//   temperature_K     | number | (0, 10000]                        | temperature_K
//   offset_K          | number | [-1000, 1000]                     | offset_K
//   variation_K       | number | [0, 1000]                         | variation_K
//   insulation        | number | [0, 1]                            | insulation
//   semantic_class    | string | SemanticClassNames()              | semantic_class
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scenes/world/material.h"
#include "scenes/world/mesh.h"
#include "scenes/world/world.h"

namespace tofir::scenes {

struct GltfExportOptions {
  // The export fails with core::Error, before anything is written, when the .glb would be
  // larger than this (GLB stores lengths as uint32; 2 GiB keeps every offset a positive int).
  uint64_t max_file_bytes = uint64_t{2} << 30;
};

// Writes the world in the given pose as one binary glTF (.glb): a node and a mesh per static
// object, a node per actor (at its body pose X_WA when the pose has one) with a child node and a
// mesh per part (at X_WP), flat normals, one glTF material per tofir material with the sensor
// properties in `extras`. The file is written to a temporary name in the same folder and
// renamed into place, so readers never see half a file; missing parent folders are created.
// Throws core::Error (naming the path) when the pose does not match the world, a mesh holds a
// non-finite vertex or an index out of range, the file would exceed the size limit, or writing
// fails.
void ExportGlb(const World& world, const WorldPose& pose, const std::string& path,
               const GltfExportOptions& options = {});

// Bounds on what an imported file may hold; every one is checked before memory is committed.
struct GltfLimits {
  uint64_t max_file_bytes = uint64_t{256} << 20;          // the .gltf/.glb itself
  uint64_t max_buffer_bytes = uint64_t{256} << 20;        // each buffer's byteLength
  uint64_t max_total_buffer_bytes = uint64_t{512} << 20;  // all buffers together
  uint64_t max_accessor_count = uint64_t{1} << 24;        // elements in one accessor
  uint64_t max_triangles = uint64_t{1} << 24;             // the whole prop, after instancing
};

struct GltfImportOptions {
  GltfLimits limits;
  // External URIs (buffers, images) must resolve inside this folder, symlinks followed; the
  // file itself must lie inside it too. Empty: the folder that holds the file.
  std::string asset_root;
  // Map glTF's Y-up/+Z-front axes onto tofir's Z-up/+X-forward ones (see the top of this
  // file). Off: coordinates are taken as they are in the file.
  bool convert_axes = true;
  // Class of materials made for glTF materials that carry no tofir extras.
  SemanticClass default_class = SemanticClass::kOther;
};

// One triangle primitive of one node of the file, in the prop frame.
struct ImportedPart {
  std::string name;   // the node's name (".<k>" appended for the k-th primitive when several)
  TriangleMesh mesh;  // prop frame (tofir axes), metres
  int material = 0;   // index into the MaterialLibrary given to ImportGltfProp
};

struct ImportedProp {
  std::string name;  // the file name without its extension
  std::vector<ImportedPart> parts;

  std::size_t TriangleCount() const;
  Bounds ComputeBounds() const;
  // All parts in one mesh (materials dropped), e.g. for a single-material StaticObject.
  TriangleMesh Merged() const;
};

// Reads a .gltf or .glb prop: every triangle primitive reachable from the default scene (all
// root nodes when the file has no scene), with node transforms applied. Materials:
// - a glTF material with tofir extras becomes that Material; when `materials` already holds one
//   of the same name it must be identical (it is then reused), otherwise the import fails;
// - one without tofir extras uses the library material of the same name when there is one,
//   else a new one is added (reflectance from the luminance of baseColorFactor, emissivity
//   0.9, air temperature, options.default_class);
// - a primitive without material uses "gltf_default" (added the same way).
// Throws core::Error with one line naming the file and what is wrong for: unreadable, truncated
// or non-glTF files, URIs that leave the asset folder or use a scheme other than data:, missing
// buffer files, limits exceeded, indices or accessors out of range, primitive modes other than
// triangles, sparse accessors, required extensions, non-finite positions or transforms, and node
// graphs that are not trees.
ImportedProp ImportGltfProp(const std::string& path, MaterialLibrary* materials,
                            const GltfImportOptions& options = {});

}  // namespace tofir::scenes
