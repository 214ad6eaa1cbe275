#include "core/rng.h"

#include <cmath>

#include "core/math.h"

namespace tofir::core {

double Rng::Normal() {
  const double u1 = 1.0 - Uniform();  // (0, 1]
  const double u2 = Uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

double NormalAt(uint64_t key) {
  const double u1 = UniformAt({key, 1}), u2 = UniformAt({key, 2});
  return std::sqrt(-2.0 * std::log1p(-u1)) * std::cos(2 * kPi * u2);
}

void NormalPairAt(uint64_t key, double* a, double* b) {
  const double u1 = UniformAt({key, 1}), u2 = UniformAt({key, 2});
  const double r = std::sqrt(-2.0 * std::log1p(-u1));
  *a = r * std::cos(2 * kPi * u2);
  *b = r * std::sin(2 * kPi * u2);
}

}  // namespace tofir::core
