#include "detector/range/segment_features.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "core/error.h"
#include "core/lens_distortion.h"

namespace tofir::detector {

namespace {

core::Vec3 PointAt(const core::ImageF& points_C, const ScanSegment& s, int k) {
  return {points_C.at(s.X(k), s.Y(k), 0), points_C.at(s.X(k), s.Y(k), 1),
          points_C.at(s.X(k), s.Y(k), 2)};
}

// Eigen's dynamic-size expressions over stack buffers: the products and sums run the same kernels
// in the same order as on heap-allocated Eigen::VectorXd / MatrixXd (so the features stay bit for
// bit those the shipped models were trained on) without a heap allocation per segment.
using DynamicMatrix = Eigen::Map<Eigen::MatrixXd, Eigen::Aligned16>;
using DynamicVector = Eigen::Map<const Eigen::VectorXd, Eigen::Aligned16>;

// Whether ldlt.rcond() of the positive semi-definite `normal` certainly exceeds 1e-12, from a
// cheap lower bound on its reciprocal condition number: ||N^-1||_1 <= sqrt(3) / lambda_min, and
// lambda_min >= 4 det / trace^2 (the other two eigenvalues' product is at most (trace / 2)^2).
// Higham's estimate behind rcond() never exceeds ||N^-1||_1 but for rounding, and the bound must
// clear 1e-12 a million-fold; where it holds the estimate (as costly as the fit) is not run.
bool SurelyConditioned(const Eigen::LDLT<Eigen::Matrix3d>& ldlt, const Eigen::Matrix3d& normal) {
  const double det = ldlt.vectorD().prod();
  const double trace = normal.trace();
  const double l1_norm = normal.cwiseAbs().colwise().sum().maxCoeff();
  return 4 * det / (trace * trace) / (std::sqrt(3.0) * l1_norm) > 1e-6;
}

// The least-squares polynomial of `degree` (1 or 2) through (u_i, s_i), i < count <=
// kDepthSamples, coefficients from the highest power (the first degree + 1 entries): the normal
// equations (u is centred and at most a few metres, so they are well conditioned), QR where they
// are singular (all u alike).
Eigen::Vector3d PolyFit(const double* u, const double* s_values, int count, int degree) {
  TOFIR_CHECK((degree == 1 || degree == 2) && count <= kDepthSamples);
  const int n = degree + 1;
  alignas(16) std::array<double, kDepthSamples * 3> a_values;
  alignas(16) std::array<double, kDepthSamples> s_copy;
  std::copy(s_values, s_values + count, s_copy.begin());
  DynamicMatrix A(a_values.data(), count, n);
  const DynamicVector s(s_copy.data(), count);
  for (int i = 0; i < count; ++i) {
    A(i, n - 1) = 1.0;
    A(i, n - 2) = u[i];
    if (degree == 2) A(i, 0) = u[i] * u[i];
  }
  const Eigen::Matrix3d normal = [&] {
    Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
    m.topLeftCorner(n, n) = A.transpose() * A;
    return m;
  }();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  rhs.head(n).noalias() = A.transpose() * s;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(normal);
  const Eigen::Vector3d x = ldlt.solve(rhs);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive() && x.allFinite() &&
      (SurelyConditioned(ldlt, normal) || ldlt.rcond() > 1e-12)) {
    return x;
  }
  // One decomposition object per shape of A and thread: compute() on it runs what a fresh one's
  // would (the same result) without its half-dozen heap allocations.
  thread_local std::array<std::array<Eigen::ColPivHouseholderQR<Eigen::MatrixXd>, 2>,
                          kDepthSamples + 1>
      qr_by_shape;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd>& qr = qr_by_shape[count][degree - 1];
  qr.compute(A);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  c.head(n) = qr.solve(s);
  return c;
}

struct DepthProfile {
  alignas(16) std::array<double, kDepthSamples> u{};  // the bins' mean t less the span's centre, m
  alignas(16) std::array<double, kDepthSamples> samples{};  // the bins' mean z, m
};

// Linear interpolation of empty bins (points sparser than the bins, or t folding back) from the
// nearest filled ones, or the nearest filled one at either end.
void FillEmpty(const std::array<int, kDepthSamples>& count, std::array<double, kDepthSamples>* v) {
  for (int k = 0; k < kDepthSamples; ++k) {
    if (count[k] > 0) continue;
    int a = k - 1, b = k + 1;
    while (a >= 0 && count[a] == 0) --a;
    while (b < kDepthSamples && count[b] == 0) ++b;
    if (a < 0) {
      (*v)[k] = (*v)[b];
    } else if (b >= kDepthSamples) {
      (*v)[k] = (*v)[a];
    } else {
      const double f = static_cast<double>(k - a) / (b - a);
      (*v)[k] = (1 - f) * (*v)[a] + f * (*v)[b];
    }
  }
}

// The rect-kernel resampling of the segment over kDepthSamples equal bins of t: each sample is
// the mean z, and sits at the mean t, of the points in its bin.
DepthProfile Resample(const std::vector<core::Vec3>& points, bool row) {
  const auto t_of = [row](const core::Vec3& p) { return row ? p.x() : p.y(); };
  const double t0 = t_of(points.front()), t1 = t_of(points.back());
  const double lo = std::min(t0, t1), span = std::max(std::abs(t1 - t0), 1e-9);
  const double centre = lo + 0.5 * span;
  DepthProfile profile;
  std::array<int, kDepthSamples> count{};
  // A bin's sums stay in registers while consecutive points fall into it: the same additions in
  // the same order as into the arrays, without a store-to-load dependency from point to point.
  int bin = -1;
  double u_sum = 0, z_sum = 0;
  int n = 0;
  const auto store = [&] {
    if (bin < 0) return;
    profile.u[bin] = u_sum;
    profile.samples[bin] = z_sum;
    count[bin] = n;
  };
  for (const core::Vec3& p : points) {
    const int b =
        std::clamp(static_cast<int>((t_of(p) - lo) / span * kDepthSamples), 0, kDepthSamples - 1);
    if (b != bin) {
      store();
      bin = b;
      u_sum = profile.u[b];
      z_sum = profile.samples[b];
      n = count[b];
    }
    u_sum += t_of(p) - centre;
    z_sum += p.z();
    ++n;
  }
  store();
  for (int k = 0; k < kDepthSamples; ++k) {
    if (count[k] == 0) {
      profile.u[k] = ((k + 0.5) / kDepthSamples - 0.5) * span;  // kept: the bin centre
      continue;
    }
    profile.u[k] /= count[k];
    profile.samples[k] /= count[k];
  }
  FillEmpty(count, &profile.samples);
  return profile;
}

void AppendShape(const std::vector<core::Vec3>& points, bool row, std::vector<double>* f) {
  const DepthProfile p = Resample(points, row);
  const double mean = DynamicVector(p.samples.data(), kDepthSamples).mean();
  for (int k = 0; k < kDepthSamples; ++k) f->push_back(p.samples[k] - mean);
  f->push_back((points.back() - points.front()).norm());
  const Eigen::Vector3d line = PolyFit(p.u.data(), p.samples.data(), kDepthSamples, 1);
  const Eigen::Vector3d quad = PolyFit(p.u.data(), p.samples.data(), kDepthSamples, 2);
  f->insert(f->end(), line.data(), line.data() + 2);
  f->insert(f->end(), quad.data(), quad.data() + 3);
  constexpr int kHalf = kDepthSamples / 2;
  const double first = PolyFit(p.u.data(), p.samples.data(), kHalf, 1)(0);
  const double second = PolyFit(p.u.data() + kHalf, p.samples.data() + kHalf, kHalf, 1)(0);
  f->push_back(core::kPi - std::atan(second) + std::atan(first));
}

// Appends the infrared features of a segment's `count` brightness samples (sample(k): NaN where
// its point has none, see InfraredSamples); returns ir_norm.
template <class Sample>
double AppendInfrared(int count, const Sample& sample, const InfraredImage& ir,
                      std::vector<double>* f) {
  if (ir.brightness.empty()) {  // no thermal frame yet: no coverage
    f->insert(f->end(), 8, 0.0);
    return 0.0;
  }
  const double sigma = std::sqrt(ir.variance);
  std::array<int, 5> histogram{};
  double sum = 0;
  int inside = 0;
  for (int k = 0; k < count; ++k) {
    const double b = sample(k);
    if (!std::isfinite(b)) continue;
    sum += b;
    ++inside;
    const double z = sigma > 0 ? (b - ir.mean) / sigma : 0.0;
    const int bin = z < -1 ? 0 : z < 0 ? 1 : z < 1 ? 2 : z < 2 ? 3 : 4;
    // Every count in a register (an increment through the bin's index waited on the last one).
    for (int h = 0; h < 5; ++h) histogram[h] += bin == h;
  }
  if (inside == 0) {
    f->insert(f->end(), 8, 0.0);
    return 0.0;
  }
  const double mean = sum / inside;
  const double norm = ir.variance > 0 ? (mean - ir.mean) / ir.variance : 0.0;
  f->push_back(mean);
  f->push_back(norm);
  for (int h : histogram) f->push_back(static_cast<double>(h) / inside);
  f->push_back(static_cast<double>(inside) / count);
  return norm;
}

// std::lround (half away from zero) as int, inline where the value fits: its library call was a
// tenth of the IR samples' time.
int RoundToInt(double v) {
  if (!(std::abs(v) < 1e9)) return static_cast<int>(std::lround(v));
  int i = static_cast<int>(v);  // towards zero
  const double rest = v - i;    // exact
  if (rest >= 0.5) ++i;
  if (rest <= -0.5) --i;
  return i;
}

constexpr float kNoBrightness = std::numeric_limits<float>::quiet_NaN();

// The thermal brightness at the nearest pixel to (u, v), NaN outside the image.
float BrightnessAtPixel(const InfraredImage& ir, double u, double v) {
  const int x = RoundToInt(u);
  const int y = RoundToInt(v);
  if (x < 0 || y < 0 || x >= ir.brightness.width() || y >= ir.brightness.height()) {
    return kNoBrightness;
  }
  return ir.brightness.at(x, y);
}

// The thermal brightness at a ToF point's projection (nearest pixel), NaN where there is none.
float BrightnessAt(const InfraredImage& ir, const core::Vec3& p_C) {
  core::Vec2 pixel;
  if (!ir.thermal.intrinsics.Project(ir.X_TC * p_C, &pixel)) return kNoBrightness;
  return BrightnessAtPixel(ir, pixel.x(), pixel.y());
}

// The pixel coordinates (u, v) in the thermal image of a row of `n` ToF points (x y z floats),
// and their depth z in the thermal camera: CameraIntrinsics::Project's operations in the same
// order, so the same pixels bit for bit, but in loops over the row, so that the divisions and the
// distortion polynomial vectorise (they were most of a frame's infrared cost). A point's pixel is
// meaningful only where it is finite and z > 0.
void ProjectRow(const InfraredImage& ir, const float* points, int n, double* u, double* v,
                double* z) {
  for (int i = 0; i < n; ++i) {
    const float* p = points + 3 * i;
    const core::Vec3 p_T = ir.X_TC * core::Vec3(p[0], p[1], p[2]);
    u[i] = p_T.x();
    v[i] = p_T.y();
    z[i] = p_T.z();
  }
  // Locals, so that the compiler need not reload them after each store through u and v.
  const std::array<double, 5> distortion = ir.thermal.intrinsics.distortion;
  const double fx = ir.thermal.intrinsics.fx, fy = ir.thermal.intrinsics.fy;
  const double cx = ir.thermal.intrinsics.cx, cy = ir.thermal.intrinsics.cy;
  for (int i = 0; i < n; ++i) {
    double x_d, y_d;
    core::DistortNormalised(distortion, u[i] / z[i], v[i] / z[i], &x_d, &y_d);
    u[i] = fx * x_d + cx;
    v[i] = fy * y_d + cy;
  }
}

// The features of a segment's points into `out`, the infrared ones from sample(k)
// (kShapeAndInfrared).
template <class Sample>
void Features(const std::vector<core::Vec3>& points, bool row, RangeFeatureSet set,
              const InfraredImage* infrared, const Sample& sample, Eigen::VectorXd* out) {
  // A thread's segments share one buffer: a heap allocation per segment was a tenth of the
  // features' time.
  thread_local std::vector<double> f;
  f.clear();
  AppendShape(points, row, &f);
  const double width = f[kDepthSamples];
  const bool with_infrared = set == RangeFeatureSet::kShapeAndInfrared;
  TOFIR_CHECK(!with_infrared || infrared != nullptr);
  const int count = static_cast<int>(points.size());
  const double ir_norm = with_infrared ? AppendInfrared(count, sample, *infrared, &f) : 0.0;
  f.push_back(width * width);
  if (with_infrared) f.push_back(ir_norm * ir_norm);
  *out = Eigen::Map<const Eigen::VectorXd>(f.data(), static_cast<Eigen::Index>(f.size()));
}

// The segment's points, in a buffer the thread's segments share.
const std::vector<core::Vec3>& SegmentPoints(const core::ImageF& points_C,
                                             const ScanSegment& segment) {
  TOFIR_CHECK(segment.size() >= 2);
  thread_local std::vector<core::Vec3> points;
  points.clear();
  for (int k = 0; k < segment.size(); ++k) points.push_back(PointAt(points_C, segment, k));
  return points;
}

}  // namespace

std::vector<std::string> SegmentFeatureNames(RangeFeatureSet set) {
  std::vector<std::string> names;
  for (int k = 0; k < kDepthSamples; ++k) names.push_back("depth_" + std::to_string(k));
  names.insert(names.end(), {"width", "line_slope", "line_intercept", "quad_a2", "quad_a1",
                             "quad_a0", "halves_angle"});
  if (set == RangeFeatureSet::kShapeAndInfrared) {
    names.insert(names.end(), {"ir_mean", "ir_norm", "ir_hist_0", "ir_hist_1", "ir_hist_2",
                               "ir_hist_3", "ir_hist_4", "ir_coverage"});
  }
  names.push_back("width_sq");
  if (set == RangeFeatureSet::kShapeAndInfrared) names.push_back("ir_norm_sq");
  return names;
}

InfraredImage InfraredImage::FromFrame(const core::ThermalFrame& frame,
                                       const core::SensorCalibration& tof,
                                       const core::SensorCalibration& thermal) {
  InfraredImage ir;
  FromFrame(frame, tof, thermal, &ir);
  return ir;
}

void InfraredImage::FromFrame(const core::ThermalFrame& frame, const core::SensorCalibration& tof,
                              const core::SensorCalibration& thermal, InfraredImage* into) {
  InfraredImage& ir = *into;
  ir.thermal = thermal;
  ir.X_TC = thermal.X_RS.inverse() * tof.X_RS;
  if (!frame.temperature_K.empty()) {
    ir.brightness = frame.temperature_K;
  } else {
    if (ir.brightness.width() != frame.width() || ir.brightness.height() != frame.height() ||
        ir.brightness.channels() != 1) {
      ir.brightness = core::ImageF(frame.width(), frame.height());
    }
    for (std::size_t i = 0; i < ir.brightness.size(); ++i) {
      ir.brightness.values()[i] = frame.counts.values()[i];
    }
  }
  double sum = 0, squares = 0;
  int n = 0;
  for (float b : ir.brightness.values()) {
    if (!std::isfinite(b)) continue;
    sum += b;
    ++n;
  }
  ir.mean = n > 0 ? sum / n : 0.0;
  for (float b : ir.brightness.values()) {
    if (std::isfinite(b)) squares += (b - ir.mean) * (b - ir.mean);
  }
  ir.variance = n > 0 ? squares / n : 0.0;
}

core::ImageF InfraredSamples(const core::ImageF& points_C, const InfraredImage& infrared) {
  core::ImageF samples;
  InfraredSamples(points_C, infrared, &samples);
  return samples;
}

void InfraredSamples(const core::ImageF& points_C, const InfraredImage& infrared,
                     core::ImageF* samples) {
  TOFIR_CHECK(points_C.channels() == 3);
  const int width = points_C.width(), height = points_C.height();
  if (samples->width() == width && samples->height() == height && samples->channels() == 1) {
    std::fill(samples->values().begin(), samples->values().end(), kNoBrightness);
  } else {
    *samples = core::ImageF(width, height, 1, kNoBrightness);
  }
  if (infrared.brightness.empty() || width == 0) return;
  std::vector<double> u(width), v(width), z(width);
  for (int y = 0; y < height; ++y) {
    const float* row = &points_C.at(0, y, 0);
    ProjectRow(infrared, row, width, u.data(), v.data(), z.data());
    for (int x = 0; x < width; ++x) {
      const float* p = row + 3 * x;
      // Project's test (z <= 0: behind the camera) on the points BrightnessAt is asked for.
      const bool finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
      if (finite && !(z[x] <= 0)) samples->at(x, y) = BrightnessAtPixel(infrared, u[x], v[x]);
    }
  }
}

Eigen::VectorXd SegmentFeatures(const core::ImageF& points_C, const ScanSegment& segment,
                                RangeFeatureSet set, const InfraredImage* infrared) {
  const std::vector<core::Vec3>& points = SegmentPoints(points_C, segment);
  Eigen::VectorXd features;
  Features(
      points, segment.axis == ScanAxis::kRow, set, infrared,
      [&](int k) { return BrightnessAt(*infrared, points[k]); }, &features);
  return features;
}

Eigen::VectorXd SegmentFeatures(const core::ImageF& points_C, const ScanSegment& segment,
                                RangeFeatureSet set, const InfraredImage* infrared,
                                const core::ImageF& infrared_samples) {
  Eigen::VectorXd features;
  SegmentFeatures(points_C, segment, set, infrared, infrared_samples, &features);
  return features;
}

void SegmentFeatures(const core::ImageF& points_C, const ScanSegment& segment, RangeFeatureSet set,
                     const InfraredImage* infrared, const core::ImageF& infrared_samples,
                     Eigen::VectorXd* features) {
  TOFIR_CHECK(set == RangeFeatureSet::kShape || (infrared_samples.width() == points_C.width() &&
                                                 infrared_samples.height() == points_C.height()));
  Features(
      SegmentPoints(points_C, segment), segment.axis == ScanAxis::kRow, set, infrared,
      [&](int k) { return infrared_samples.at(segment.X(k), segment.Y(k)); }, features);
}

}  // namespace tofir::detector
