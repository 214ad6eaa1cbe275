// How hard a sensor samples its pixels (docs/sensors.md "Render quality"): one setting for the
// whole rig, chosen by `tofir render|run|dataset|demo|calibrate --quality` and applied by each
// sensor's parameters (ApplyQuality) when sensors::MakeSensor makes it. The physics of a ray
// (noise, media, multipath, mirror bounces, lamps, projector shadows) is the same at every
// quality; only the number of rays per pixel and the adaptive refinement change.
//
//   draft      one primary ray per pixel (per pixel and bucket for the ToF) at its centre, no
//              adaptive refinement: no supersampling at edges, texture or mirror strata, no
//              lateral-noise rays (Kinect); ToF buckets 1-3 of a still camera redo only the
//              pixels an actor may cross, as standard does (the others' light is exact)
//   standard   each preset's own sampling (adaptive by default): today's behaviour, the default
//   reference  brute force: every pixel's full n x n footprint (samples_per_pixel, 16 by
//              default) in every ToF bucket; the Kinect's shifted ray for every pixel
#pragma once

#include <string>

namespace tofir::sensors {

enum class RenderQuality { kDraft, kStandard, kReference };

// "draft", "standard", "reference".
const char* RenderQualityName(RenderQuality quality);
// The quality of a name of RenderQualityName; core::Error naming the choices otherwise.
RenderQuality ParseRenderQuality(const std::string& name);

}  // namespace tofir::sensors
