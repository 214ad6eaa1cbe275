// The statistical regression tier (as Mitsuba 3's src/render/tests/test_renders.py): small fixed
// renders of an analytic scene, each rendered with K noise realisations (K seeds), summarised per
// pixel by mean and variance and stored in tests/data/reference/; a test renders new realisations
// with other seeds and compares them pixel by pixel with Welch's t-test, Sidak-corrected for the
// number of pixels, at an overall false-alarm probability alpha.
//
// Regenerate the references (after an intended change of a renderer's output statistics):
//   cmake --build build --target tofir_make_references
//   build/tests/tofir_make_references tests/data/reference
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/image.h"

namespace tofir::testing {

// The scene every reference render sees, as an inline primitives scenario: a back wall at 3 m
// filling both fields of view, a warm box whose face is at 2.2 m and a hot sphere at 1.8 m, so that
// the images hold flat regions, depth and temperature edges (mixed pixels) and a curved surface.
extern const char* const kReferenceScene;

// The sensors rendered: "tof" gives the images "tof_distance_m" and "tof_amplitude_e" (176 x 144,
// the SR4000 defaults), "thermal" the image "thermal_temperature_K" (a 120 x 90 A300).
extern const char* const kReferenceSensors[2];
using RenderedImages = std::map<std::string, core::ImageF>;

// The references are the statistics of seeds 1 .. kReferenceSamples; a test's candidate those of
// kCandidateSamples seeds from kCandidateFirstSeed on, independent realisations of the same
// renderer. Files: <dir>/<image name>.stats, one per image of RenderReferenceImages.
constexpr uint64_t kReferenceFirstSeed = 1;
constexpr int kReferenceSamples = 128;
constexpr uint64_t kCandidateFirstSeed = 1001;
constexpr int kCandidateSamples = 48;

// Renders realisation `seed` of a sensor's reference images (2 threads: outputs do not depend on
// the thread count).
RenderedImages RenderReferenceImages(const std::string& sensor, uint64_t seed);

// Per-pixel sample mean and (unbiased, n - 1) variance of `samples` realisations (row-major).
struct PixelStatistics {
  int width = 0, height = 0, samples = 0;
  std::vector<float> mean, variance;
};

// The statistics of a sensor's images over the seeds first_seed, first_seed + 1, ... (count
// seeds).
std::map<std::string, PixelStatistics> RenderStatistics(const std::string& sensor,
                                                        uint64_t first_seed, int count);

// Per-pixel statistics of equally sized images (at least two).
PixelStatistics Summarise(const std::vector<const core::ImageF*>& images);

// <dir>/<name>.stats: magic "TOFIRST1", int32 width, height, samples, then float32 mean and
// float32 variance (row-major, little-endian). Read throws core::Error naming the file.
void WriteStatistics(const std::string& path, const PixelStatistics& stats);
PixelStatistics ReadStatistics(const std::string& path);

// Two-sided p-value of Student's t distribution with `dof` degrees of freedom at t:
// I_{dof / (dof + t^2)}(dof / 2, 1 / 2), the regularised incomplete beta function.
double StudentTwoSidedP(double t, double dof);

// The outcome of comparing a candidate with a reference pixel by pixel.
struct WelchComparison {
  int width = 0, height = 0;
  std::vector<double> t;          // Welch's t per pixel (row-major)
  std::vector<double> p;          // its two-sided p-value (0 where a mean is NaN)
  std::vector<uint8_t> rejected;  // 1 where the pixel's p-value is below pixel_alpha
  double pixel_alpha = 0;         // Sidak: 1 - (1 - alpha)^(1 / pixels)
  int rejected_count = 0;
  double min_p = 1;  // smallest p-value over the pixels
};

// Welch's t-test per pixel: t = (m_a - m_b) / sqrt(v_a / n_a + v_b / n_b) with the
// Welch-Satterthwaite degrees of freedom; a pixel whose two variances are both 0 is rejected
// exactly when its means differ. The images must have the same size.
WelchComparison CompareWelch(const PixelStatistics& reference, const PixelStatistics& candidate,
                             double alpha);

// An RGB PNG of the pixels' significance, log p / log pixel_alpha (black: the means agree, white:
// at the rejection threshold), red where rejected.
void WriteErrorImage(const std::string& path, const WelchComparison& comparison);

}  // namespace tofir::testing
