#include "core/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace tofir::core {
namespace {

TEST(Rng, SameKeySameNumbers) {
  Rng a(42, Stream::kWorld, 7), b(42, Stream::kWorld, 7);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.NextU64(), b.NextU64());
  EXPECT_EQ(UniformAt({1, 2, 3}), UniformAt({1, 2, 3}));
}

TEST(Rng, StreamsDiffer) {
  Rng a(42, Stream::kWorld), b(42, Stream::kPeople);
  EXPECT_NE(a.NextU64(), b.NextU64());
  EXPECT_NE(UniformAt({1, 2, 3}), UniformAt({1, 2, 4}));
}

// Moments of 200k draws: the standard errors are 0.29/sqrt(n) ~ 6.5e-4 for the uniform mean and
// ~2.2e-3 / 3.2e-3 for the normal mean / variance, so 5-sigma bounds are used.
// A key folded from a shared prefix is the key hashed whole (the renderers fold each frame's
// prefix once).
TEST(Rng, KeyHashOfAPrefixExtendsLikeTheWholeKey) {
  const KeyHash prefix({7, 4, 12, 1});
  EXPECT_EQ(prefix.value(), HashKey({7, 4, 12, 1}));
  EXPECT_EQ(prefix.Then(5).Then(0).Then(2).value(), HashKey({7, 4, 12, 1, 5, 0, 2}));
  EXPECT_EQ(prefix.Then(5).ThenMixed(Mix64(3)).value(), HashKey({7, 4, 12, 1, 5, 3}));
  EXPECT_EQ(prefix.Then(9).Uniform(), UniformAt({7, 4, 12, 1, 9}));
  EXPECT_EQ(KeyHash().value(), HashKey({}));
}

TEST(Rng, UniformAndNormalMoments) {
  Rng rng(7, Stream::kSensorNoise);
  const int n = 200000;
  double su = 0, sn = 0, snn = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double z = rng.Normal();
    sn += z;
    snn += z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 5 * 6.5e-4);
  EXPECT_NEAR(sn / n, 0.0, 5 * 2.3e-3);
  EXPECT_NEAR(snn / n - (sn / n) * (sn / n), 1.0, 5 * 3.2e-3);
}

}  // namespace
}  // namespace tofir::core
