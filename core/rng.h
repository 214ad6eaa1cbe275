// Counter-based random numbers (docs/architecture.md): every value is a pure function of a
// key (seed, stream, frame, sensor, pixel, sample, dimension), so results never depend on
// thread scheduling. The mixer is SplitMix64's finaliser applied to a running hash of the key.
#pragma once

#include <cstdint>
#include <initializer_list>

namespace tofir::core {

inline uint64_t Mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// The running hash of an ordered list of integers, h = Mix64(h ^ Mix64(k)) per element: keys
// sharing a prefix (seed, stream, frame, sensor) fold it once and then only their own elements,
// KeyHash({a, b}).Then(c).value() == HashKey({a, b, c}).
class KeyHash {
 public:
  KeyHash() = default;
  explicit KeyHash(std::initializer_list<uint64_t> key) {
    for (uint64_t k : key) h_ = Mix64(h_ ^ Mix64(k));
  }
  KeyHash Then(uint64_t k) const { return ThenMixed(Mix64(k)); }
  // Then(k) for mixed = Mix64(k) computed once by the caller.
  KeyHash ThenMixed(uint64_t mixed) const {
    KeyHash next;
    next.h_ = Mix64(h_ ^ mixed);
    return next;
  }
  uint64_t value() const { return h_; }
  // Uniform in [0, 1) with 53 bits of the hash (UniformAt of the key).
  double Uniform() const { return static_cast<double>(h_ >> 11) * 0x1.0p-53; }

 private:
  uint64_t h_ = 0x2545f4914f6cdd1dull;
};

// Hash of an ordered list of integers.
inline uint64_t HashKey(std::initializer_list<uint64_t> key) { return KeyHash(key).value(); }

// Named streams so that different uses of one seed never share numbers.
enum class Stream : uint64_t {
  kWorld = 1,
  kPeople = 2,
  kSensorNoise = 3,
  kPixelSamples = 4,
  kDataset = 5,
  kOdometry = 6,
};

// A small generator for sequential draws inside one keyed context (e.g. building one world).
class Rng {
 public:
  explicit Rng(uint64_t key) : state_(key) {}
  Rng(uint64_t seed, Stream stream, uint64_t sub = 0)
      : state_(HashKey({seed, static_cast<uint64_t>(stream), sub})) {}

  uint64_t NextU64() { return Mix64(state_ += 0x9e3779b97f4a7c15ull); }
  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Integer in [0, n).
  uint64_t Below(uint64_t n) { return n ? NextU64() % n : 0; }
  // Standard normal by Box-Muller (one value per call; deterministic).
  double Normal();

 private:
  uint64_t state_;
};

// One uniform number in [0, 1) for a full key: the per-pixel, per-sample form.
inline double UniformAt(std::initializer_list<uint64_t> key) { return KeyHash(key).Uniform(); }

// A standard normal for a key, by Box-Muller from UniformAt({key, 1}) and UniformAt({key, 2}).
double NormalAt(uint64_t key);
// Both Box-Muller outputs of that pair of uniforms: two independent standard normals, *a equal
// to NormalAt(key).
void NormalPairAt(uint64_t key, double* a, double* b);

}  // namespace tofir::core
