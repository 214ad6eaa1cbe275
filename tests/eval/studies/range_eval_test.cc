// The person categories of eval-detector (eval/studies/range_eval.h) by hand: each rule and its
// boundaries (0.8, 0.7 and 0.2 visible, the camera's reach, a box the image border cuts).
#include "eval/studies/range_eval.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace tofir::eval {
namespace {

RangePersonTruth Person(const std::string& pose, const std::string& carrying, double visible) {
  RangePersonTruth p;
  p.pose = pose;
  p.carrying = carrying;
  p.visible_fraction = visible;
  return p;
}

// The categories a person is in, at 3 m from a camera reaching 5 m.
std::vector<std::string> CategoriesOf(const RangePersonTruth& p, double range_m = 3.0) {
  std::vector<std::string> in;
  for (const std::string& c : PersonCategoryNames()) {
    if (InPersonCategory(c, p, range_m, 5.0)) in.push_back(c);
  }
  return in;
}

using Names = std::vector<std::string>;

TEST(PersonCategory, EachRuleAndItsBoundaries) {
  EXPECT_EQ(CategoriesOf(Person("standing", "none", 1.0)), (Names{"all", "easy"}));
  EXPECT_EQ(CategoriesOf(Person("walking", "none", 0.8)), (Names{"all", "easy"}));
  EXPECT_EQ(CategoriesOf(Person("walking", "none", 0.75)), (Names{"all"}));
  EXPECT_EQ(CategoriesOf(Person("walking", "none", 0.69)), (Names{"all", "occluded"}));
  EXPECT_EQ(CategoriesOf(Person("walking", "none", 0.2)), (Names{"all", "occluded"}));
  EXPECT_EQ(CategoriesOf(Person("walking", "none", 0.19)), (Names{"all"}));
  EXPECT_EQ(CategoriesOf(Person("standing", "tripod", 0.85)), (Names{"all", "tripod"}));
  EXPECT_EQ(CategoriesOf(Person("standing", "toolbox", 0.95)), (Names{"all"}));
  EXPECT_EQ(CategoriesOf(Person("sitting", "none", 0.82)), (Names{"all", "sitting"}));
  EXPECT_EQ(CategoriesOf(Person("crouching", "none", 1.0)), (Names{"all"}));
  // Beyond the reach, or cut by the border: only `all`.
  EXPECT_EQ(CategoriesOf(Person("standing", "none", 1.0), 5.01), (Names{"all"}));
  RangePersonTruth cut = Person("standing", "none", 1.0);
  cut.truncated = true;
  EXPECT_EQ(CategoriesOf(cut), (Names{"all"}));
  EXPECT_THROW(InPersonCategory("kneeling", Person("standing", "none", 1.0), 3.0, 5.0),
               core::Error);
}

}  // namespace
}  // namespace tofir::eval
