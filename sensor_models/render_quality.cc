#include "sensor_models/render_quality.h"

#include "core/error.h"

namespace tofir::sensors {

const char* RenderQualityName(RenderQuality quality) {
  switch (quality) {
    case RenderQuality::kDraft:
      return "draft";
    case RenderQuality::kStandard:
      return "standard";
    case RenderQuality::kReference:
      return "reference";
  }
  TOFIR_CHECK(false);
  return "";
}

RenderQuality ParseRenderQuality(const std::string& name) {
  for (RenderQuality q :
       {RenderQuality::kDraft, RenderQuality::kStandard, RenderQuality::kReference}) {
    if (name == RenderQualityName(q)) return q;
  }
  throw core::Error("render quality must be draft, standard or reference, got '" + name + "'");
}

}  // namespace tofir::sensors
