// The report's numbers (eval/sweep/sweep_statistics.h): percentiles against NumPy's
// numpy.percentile (default method "linear"), Euro NCAP's band edges, fields as numbers.
#include "eval/sweep/sweep_statistics.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/test_util.h"

namespace tofir::eval {
namespace {

TEST(SweepStatistics, PercentilesMatchNumpy) {
  const std::vector<std::vector<double>> samples = {
      {4.2}, {1, 2}, {9.5, 3.25, 7, 7, 12.5, 0.5, 8}, {10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0}};
  const std::vector<double> ps = {0, 0.05, 0.5, 0.95, 1};
  const std::string script = "import json, numpy as np; s = json.loads('" +
                             nlohmann::json(samples).dump() +
                             "'); print(json.dumps([[float(np.percentile(x, 100 * p)) for p in " +
                             nlohmann::json(ps).dump() + "] for x in s]))";
  std::string out;
  ASSERT_EQ(testing::RunCommand(std::string(TOFIR_PYTHON) + " -c \"" + script + "\"", &out), 0)
      << out;
  const nlohmann::json numpy = nlohmann::json::parse(out);
  for (std::size_t s = 0; s < samples.size(); ++s) {
    for (std::size_t i = 0; i < ps.size(); ++i) {
      // Both interpolate the same two order statistics: equal to rounding.
      EXPECT_NEAR(Percentile(samples[s], ps[i]), numpy[s][i].get<double>(), 1e-12)
          << "sample " << s << " p " << ps[i];
    }
  }
}

TEST(SweepStatistics, ImpactBandsAreEuroNcaps) {
  EXPECT_EQ(ImpactBandOf(0), 0);
  EXPECT_EQ(ImpactBandOf(0.01), 1);
  EXPECT_EQ(ImpactBandOf(9.99), 1);
  EXPECT_EQ(ImpactBandOf(10), 2);
  EXPECT_EQ(ImpactBandOf(19.99), 2);
  EXPECT_EQ(ImpactBandOf(20), 3);
  EXPECT_EQ(ImpactBandOf(29.99), 3);
  EXPECT_EQ(ImpactBandOf(30), 4);
  EXPECT_EQ(ImpactBandOf(80), 4);
  ASSERT_EQ(ImpactBands().size(), 5u);
  EXPECT_STREQ(ImpactBands()[0].label, "0 km/h");
  EXPECT_STREQ(ImpactBands()[4].label, ">= 30 km/h");
}

TEST(SweepStatistics, FieldsAsNumbers) {
  EXPECT_EQ(FieldNumber("true"), 1.0);
  EXPECT_EQ(FieldNumber("false"), 0.0);
  EXPECT_EQ(FieldNumber("2.5"), 2.5);
  EXPECT_FALSE(FieldNumber(""));  // no value is not 0
  EXPECT_FALSE(FieldNumber("fusion"));
  EXPECT_FALSE(FieldNumber("nan"));
}

}  // namespace
}  // namespace tofir::eval
