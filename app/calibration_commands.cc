#include "app/calibration_commands.h"

#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "eval/dataset/calibration_file.h"
#include "eval/studies/calibration_refinement.h"

namespace tofir::app {
namespace {

struct RefineArguments {
  eval::CalibrationRefinementOptions options;
  std::string out;
  int threads = 0;
};

int RefineCalibration(RefineArguments& a) {
  const ThreadLimit limit(a.threads);
  a.options.refinement.threads = ThreadCount(a.threads);
  const eval::CalibrationRefinement r = eval::RefineCalibration(a.options);
  MakeParentFolder(a.out);
  eval::WriteCalibrationFile(a.out, r.truth, r.refined);
  std::printf("%s\n", eval::RefinementSummary(r, a.options).dump(2).c_str());
  return 0;
}

}  // namespace

void AddCalibrationCommands(CLI::App& app, CommandTable& table) {
  auto a = std::make_shared<RefineArguments>();
  CLI::App* refine = app.add_subcommand(
      "refine-calibration",
      "Refine the believed ToF -> thermal extrinsics of a dataset from its measurements: ToF "
      "depth edges (and optionally amplitude edges), projected into the thermal image through a "
      "candidate pose, are scored on the thermal image's smoothed gradient magnitude, summed over "
      "the frames and maximised over the thermal camera's rotation and translation (OpenCV's "
      "Nelder-Mead simplex, coarse to fine). Writes OUT in the layout of the frames' "
      "calibration.yaml (`true` copied, `believed` refined) and prints a JSON summary (the "
      "correction, the objective before and after, the frames used, the errors against `true`); "
      "progress on stderr. docs/calibration.md.");
  refine
      ->add_option("DATA", a->options.data_dir,
                   "dataset folder (frames/NNNNNN) or one frame folder, with <tof>_depth_mm.png, "
                   "a thermal image and calibration.yaml; all frames must share one believed "
                   "calibration")
      ->required()
      ->check(kNonEmptyPath);
  refine->add_option("--out", a->out, "refined calibration file (YAML, written atomically)")
      ->required()
      ->check(kNonEmptyPath);
  refine->add_option("--tof", a->options.tof_sensor, "ToF sensor name (default tof)");
  refine->add_option("--thermal", a->options.thermal_sensor,
                     "thermal sensor name, the camera whose pose is refined (default thermal)");
  refine
      ->add_option("--max-frames", a->options.max_frames,
                   "use at most N frames, evenly spaced over the dataset (default 0: all)")
      ->check(kWholeNumber);
  const std::map<std::string, detector::RefinedParameters> parameters = {
      {"rotation", detector::RefinedParameters::kRotation},
      {"rotation+xy", detector::RefinedParameters::kRotationAndLateral},
      {"all", detector::RefinedParameters::kAll}};
  refine
      ->add_option("--parameters", a->options.refinement.parameters,
                   "what moves: rotation (the believed translation kept), rotation+xy (and the "
                   "translation across the thermal camera's optical axis) or all (six); "
                   "default " +
                       std::string(detector::ParameterName(a->options.refinement.parameters)))
      ->transform(CLI::CheckedTransformer(parameters));
  refine
      ->add_option("--amplitude-weight", a->options.edges.amplitude_weight,
                   "weight of ToF amplitude edges beside depth edges (weight 1); default " +
                       std::to_string(a->options.edges.amplitude_weight).substr(0, 4) +
                       ", 0: depth edges only")
      ->check(CLI::Range(0.0, 10.0));
  AddThreadsOption(refine, &a->threads);
  table.Add(refine, [a] { return RefineCalibration(*a); });
}

}  // namespace tofir::app
