#include "detector/thermal/thermal_classifier.h"

#include <cmath>
#include <cstdint>
#include <exception>

#include "core/error.h"
#include "detector/model_storage.h"
#include "detector/thermal/mlp_classifier.h"
#include "detector/thermal/parzen_classifier.h"
#include "detector/thermal/svm_classifier.h"
#include "detector/thermal/template_classifier.h"

namespace tofir::detector {
namespace {

constexpr const char* kFormat = "tofir_thermal_classifier";

}  // namespace

int LabelledRois::positives() const {
  int n = 0;
  for (int label : labels) n += label != 0;
  return n;
}

const std::vector<std::string>& ClassifierNames() {
  static const std::vector<std::string> names = {"template", "parzen", "mlp", "svm"};
  return names;
}

std::unique_ptr<ThermalClassifier> MakeClassifier(const std::string& name) {
  if (name == "template") return std::make_unique<TemplateClassifier>();
  if (name == "parzen") return std::make_unique<ParzenClassifier>();
  if (name == "mlp") return std::make_unique<MlpClassifier>();
  if (name == "svm") return std::make_unique<SvmClassifier>();
  throw core::Error("unknown classifier '" + name + "' (template, parzen, mlp, svm)");
}

void SaveClassifier(const ThermalClassifier& classifier, const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::WRITE | cv::FileStorage::BASE64);
  } catch (const cv::Exception&) {
  }
  if (!fs.isOpened()) throw core::Error(path + ": cannot write model file");
  fs << "format" << kFormat;
  fs << "version" << kClassifierFormatVersion;
  fs << "type" << classifier.Name();
  fs << "model"
     << "{";
  classifier.Write(fs);
  fs << "}";
  fs.release();
}

std::unique_ptr<ThermalClassifier> LoadClassifier(const std::string& path) {
  cv::FileStorage fs = OpenModelStorage(path);
  const cv::FileNode format = fs["format"];
  if (!format.isString() || format.string() != kFormat) {
    throw core::Error(path + ": key 'format' must be '" + kFormat + "' (not a tofir model file)");
  }
  const cv::FileNode version = fs["version"];
  if (!version.isInt() || static_cast<int>(version) < kOldestClassifierFormatVersion ||
      static_cast<int>(version) > kClassifierFormatVersion) {
    throw core::Error(
        path + ": key 'version' must be " + std::to_string(kOldestClassifierFormatVersion) +
        " to " + std::to_string(kClassifierFormatVersion) + " (the versions this build reads)");
  }
  const cv::FileNode type = fs["type"];
  if (!type.isString()) throw core::Error(path + ": key 'type' missing");
  std::unique_ptr<ThermalClassifier> classifier;
  try {
    classifier = MakeClassifier(type.string());
  } catch (const core::Error& e) {
    throw core::Error(path + ": key 'type': " + e.what());
  }
  const int oldest = classifier->OldestFormatVersion();
  if (static_cast<int>(version) < oldest) {
    throw core::Error(path + ": key 'version': " + type.string() + " models of version " +
                      std::to_string(static_cast<int>(version)) + " mean something else to " +
                      "this build (" + type.string() +
                      " needs version >= " + std::to_string(oldest) + "); retrain it");
  }
  const cv::FileNode model = fs["model"];
  if (!model.isMap()) throw core::Error(path + ": key 'model' missing or not a map");
  try {
    classifier->Read(model, path);
  } catch (const cv::Exception& e) {
    throw core::Error(path + ": damaged model (" + std::string(e.err) + ")");
  }
  return classifier;
}

cv::Mat ReadMatKey(const cv::FileNode& model, const std::string& key, const std::string& file,
                   int rows, int cols) {
  const cv::FileNode node = model[key];
  // OpenCV allocates rows x cols before reading the data, so a header claiming more values than
  // the data holds is refused first (a fuzzer input asked for 240 GB; tests/data/fuzz/model/).
  if (node.isMap() && (!node["rows"].isInt() || !node["cols"].isInt() ||
                       int64_t{static_cast<int>(node["rows"])} * static_cast<int>(node["cols"]) >
                           static_cast<int64_t>(node["data"].size()))) {
    throw core::Error(file + ": key 'model." + key +
                      "' needs whole-number rows and cols and that many values");
  }
  cv::Mat m;
  if (!node.empty()) {
    try {
      node >> m;
    } catch (const cv::Exception&) {
      m.release();
    }
  }
  if (m.empty()) throw core::Error(file + ": key 'model." + key + "' missing or not a matrix");
  if ((rows >= 0 && m.rows != rows) || (cols >= 0 && m.cols != cols)) {
    throw core::Error(file + ": key 'model." + key + "' has shape " + std::to_string(m.rows) + "x" +
                      std::to_string(m.cols) + ", expected " +
                      (rows >= 0 ? std::to_string(rows) : std::string("N")) + "x" +
                      (cols >= 0 ? std::to_string(cols) : std::string("N")));
  }
  cv::Mat out;
  m.convertTo(out, CV_64F);
  for (auto it = out.begin<double>(); it != out.end<double>(); ++it) {
    if (!std::isfinite(*it)) throw core::Error(file + ": key 'model." + key + "' is not finite");
  }
  return out;
}

double ReadRealKey(const cv::FileNode& model, const std::string& key, const std::string& file) {
  const cv::FileNode node = model[key];
  if (!node.isReal() && !node.isInt()) {
    throw core::Error(file + ": key 'model." + key + "' missing or not a number");
  }
  const double v = static_cast<double>(node);
  if (!std::isfinite(v)) throw core::Error(file + ": key 'model." + key + "' is not finite");
  return v;
}

}  // namespace tofir::detector
