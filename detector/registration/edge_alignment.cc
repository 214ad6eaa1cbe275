#include "detector/registration/edge_alignment.h"

#include <cmath>

#include "core/threading.h"
#include "detector/registration/thermal_edges.h"

namespace tofir::detector {

float SampleBilinear(const cv::Mat& field, double u, double v) {
  // The last row and column are left out: every sample then has its four neighbours.
  if (!(u >= 0 && v >= 0 && u < field.cols - 1 && v < field.rows - 1)) return 0;
  const int x0 = static_cast<int>(u), y0 = static_cast<int>(v);
  const double a = u - x0, b = v - y0;
  const float* r0 = field.ptr<float>(y0);
  const float* r1 = field.ptr<float>(y0 + 1);
  return static_cast<float>((1 - b) * ((1 - a) * r0[x0] + a * r0[x0 + 1]) +
                            b * ((1 - a) * r1[x0] + a * r1[x0 + 1]));
}

EdgeAlignment::EdgeAlignment(const std::vector<RegistrationFrame>& frames,
                             const core::CameraIntrinsics& thermal, double radius_px, int threads)
    : frames_(frames), thermal_(thermal), fields_(frames.size()), threads_(threads) {
  core::ParallelFor(
      static_cast<int64_t>(frames.size()), 1, threads, [&](int64_t begin, int64_t end) {
        for (int64_t f = begin; f < end; ++f) {
          cv::Mat field = InverseDistanceTransform(frames[f].thermal_edges, radius_px);
          fields_[f] = field - cv::mean(field)[0];
        }
      });
  for (const RegistrationFrame& frame : frames) {
    for (const EdgePoint& e : frame.tof_edges) total_weight_ += e.weight;
  }
}

double EdgeAlignment::Score(const core::Transform& X_TC) const {
  if (!(total_weight_ > 0)) return 0;
  // Per-frame sums added in frame order: the same total on any number of threads.
  std::vector<double> sums(frames_.size(), 0.0);
  core::ParallelFor(static_cast<int64_t>(frames_.size()), 1, threads_,
                    [&](int64_t begin, int64_t end) {
                      for (int64_t f = begin; f < end; ++f) {
                        double sum = 0;
                        for (const EdgePoint& e : frames_[f].tof_edges) {
                          core::Vec2 pixel;
                          if (!thermal_.Project(X_TC * e.p_C, &pixel)) continue;
                          sum += e.weight * SampleBilinear(fields_[f], pixel.x(), pixel.y());
                        }
                        sums[f] = sum;
                      }
                    });
  double total = 0;
  for (double s : sums) total += s;
  return total / total_weight_;
}

}  // namespace tofir::detector
