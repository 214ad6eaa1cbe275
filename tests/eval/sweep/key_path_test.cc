// Setting scenario keys by path (eval/sweep/key_path.h): map keys, list items, created map keys,
// and the one-line errors for paths that are not there.
#include "eval/sweep/key_path.h"

#include <gtest/gtest.h>

#include <string>

#include "core/config_reader.h"
#include "core/error.h"

namespace tofir::eval {
namespace {

const char* kScenario =
    "seed: 7\n"
    "media:\n"
    "  - {type: dust, visibility_m: 30}\n"
    "people:\n"
    "  - {name: walker, clothing: overalls}\n"
    "  - {name: runner, clothing: coat}\n"
    "vehicle: {type: lhd, speed_mps: 3}\n";

// The node at `path` of the emitted document, read back by the project's YAML reader.
core::ConfigNode Reread(const YamlDocument& doc) {
  return core::ConfigNode::LoadString(doc.Emit(), "copy.yaml");
}

std::string SetError(const std::string& path, const std::string& value) {
  YamlDocument doc(kScenario, "s.yaml");
  try {
    doc.Set(path, value);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(KeyPath, ParsesKeysAndIndices) {
  const std::vector<KeyPathStep> steps = ParseKeyPath("rig.sensors[1].rate_hz");
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_EQ(steps[0].key, "rig");
  EXPECT_EQ(steps[1].key, "sensors");
  EXPECT_TRUE(steps[2].IsIndex());
  EXPECT_EQ(steps[2].index, 1u);
  EXPECT_EQ(steps[3].key, "rate_hz");
  for (const char* bad : {"", "a..b", "[0]", "a[x]", "a[]", "a.", "a b", "a[0]b"}) {
    EXPECT_THROW(ParseKeyPath(bad), core::Error) << bad;
  }
}

TEST(KeyPath, ReplacesMapValuesAndListItems) {
  YamlDocument doc(kScenario, "s.yaml");
  doc.Set("vehicle.speed_mps", "5.5");
  doc.Set("media[0].visibility_m", "10");
  doc.Set("people[1].clothing", "reflective_vest");
  const core::ConfigNode root = Reread(doc);
  EXPECT_EQ(root.Child("vehicle").Get<double>("speed_mps"), 5.5);
  EXPECT_EQ(root.Child("vehicle").Get<std::string>("type"), "lhd");  // untouched
  const std::vector<core::ConfigNode> media = root.Child("media").Items();
  ASSERT_EQ(media.size(), 1u);
  EXPECT_EQ(media[0].Get<double>("visibility_m"), 10);
  EXPECT_EQ(media[0].Get<std::string>("type"), "dust");
  const std::vector<core::ConfigNode> people = root.Child("people").Items();
  EXPECT_EQ(people[0].Get<std::string>("clothing"), "overalls");
  EXPECT_EQ(people[1].Get<std::string>("clothing"), "reflective_vest");
  EXPECT_EQ(root.Get<int>("seed"), 7);
}

TEST(KeyPath, ValuesAreYaml) {
  YamlDocument doc(kScenario, "s.yaml");
  doc.Set("vehicle.start_m", "[1, 2, 0]");
  doc.Set("media[0]", "{type: mist, visibility_m: 8}");
  const core::ConfigNode root = Reread(doc);
  EXPECT_EQ(root.Child("vehicle").Get<Eigen::Vector3d>("start_m"), Eigen::Vector3d(1, 2, 0));
  EXPECT_EQ(root.Child("media").Items()[0].Get<std::string>("type"), "mist");
  EXPECT_NE(SetError("seed", ""), "no error");
  EXPECT_NE(SetError("seed", "[1, 2"), "no error");
}

TEST(KeyPath, CreatesMissingMapKeys) {
  YamlDocument doc(kScenario, "s.yaml");
  doc.Set("detector.pipeline", "fusion");
  doc.Set("detector.safety.horizon_s", "4");
  doc.Set("vehicle.reaction_s", "0.5");
  const core::ConfigNode root = Reread(doc);
  EXPECT_EQ(root.Child("detector").Get<std::string>("pipeline"), "fusion");
  EXPECT_EQ(root.Child("detector").Child("safety").Get<double>("horizon_s"), 4);
  EXPECT_EQ(root.Child("vehicle").Get<double>("reaction_s"), 0.5);
}

TEST(KeyPath, AFailedSetLeavesTheDocumentAsItWas) {
  YamlDocument doc(kScenario, "s.yaml");
  EXPECT_THROW(doc.Set("rig.sensors[0].rate_hz", "5"), core::Error);
  EXPECT_EQ(doc.Emit(), YamlDocument(kScenario, "s.yaml").Emit());
}

TEST(KeyPath, CopiesAreIndependent) {
  const YamlDocument base(kScenario, "s.yaml");
  YamlDocument copy = base;
  copy.Set("media[0].visibility_m", "5");
  EXPECT_EQ(Reread(base).Child("media").Items()[0].Get<double>("visibility_m"), 30);
  EXPECT_EQ(Reread(copy).Child("media").Items()[0].Get<double>("visibility_m"), 5);
}

TEST(KeyPath, PathsThatAreNotThereAreErrors) {
  EXPECT_EQ(SetError("media[1].visibility_m", "5"), "media has 1 item: no media[1]");
  EXPECT_EQ(SetError("people[2].clothing", "coat"), "people has 2 items: no people[2]");
  EXPECT_EQ(SetError("media.visibility_m", "5"),
            "media is a list, not a map: no media.visibility_m");
  EXPECT_EQ(SetError("vehicle[0]", "5"), "vehicle is a map, not a list: no vehicle[0]");
  EXPECT_EQ(SetError("seed.value", "5"), "seed is a value ('7'), not a map: no seed.value");
  // Lists are never created: an index needs a list that is there.
  EXPECT_EQ(SetError("rig.sensors[0].rate_hz", "5"),
            "rig.sensors is not in the scenario: rig.sensors[0] needs a list there");
}

}  // namespace
}  // namespace tofir::eval
