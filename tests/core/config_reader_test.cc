#include "core/config_reader.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

namespace tofir::core {
namespace {

// The error `fn` throws; a test failure when it throws none.
template <typename Fn>
Error ErrorOf(Fn fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return Error("no error");
}

TEST(Range, ContainsAndPrints) {
  EXPECT_TRUE(Range::Closed(1, 2).Contains(1));
  EXPECT_TRUE(Range::Closed(1, 2).Contains(2));
  EXPECT_FALSE(Range::Open(1, 2).Contains(1));
  EXPECT_FALSE(Range::Open(1, 2).Contains(2));
  EXPECT_FALSE(Range::Positive().Contains(0));
  EXPECT_TRUE(Range::NonNegative().Contains(0));
  EXPECT_FALSE(Range::Any().Contains(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(Range::Any().Contains(std::numeric_limits<double>::infinity()));
  EXPECT_EQ(Range::Closed(1, 2.3).ToString(), "in [1, 2.3]");
  EXPECT_EQ(Range::Open(0, 180).ToString(), "in (0, 180)");
  EXPECT_EQ(Range::Positive().ToString(), "> 0");
  EXPECT_EQ(Range::NonNegative().ToString(), ">= 0");
  EXPECT_EQ(Range::Any().ToString(), "a finite number");
}

TEST(NearestWord, SuggestsOnlySmallTypos) {
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("seed", "seed"), 0);
  // A swap of two adjacent letters is one edit, so the intended key wins over look-alikes.
  EXPECT_EQ(EditDistance("lenght_m", "length_m"), 1);
  EXPECT_EQ(NearestWord("lenght_m", {"height_m", "length_m", "width_m"}), "length_m");
  const std::vector<std::string> keys = {"length_m", "width_m", "height_m"};
  EXPECT_EQ(NearestWord("lenth_m", keys), "length_m");
  EXPECT_EQ(NearestWord("widht_m", {"width_m"}), "width_m");  // a swap is two edits
  EXPECT_EQ(NearestWord("widht_m", keys), "width_m");
  EXPECT_EQ(NearestWord("colour", keys), "");  // nothing close
  EXPECT_EQ(NearestWord("x", {}), "");
}

TEST(NearestWord, NoSuggestionForWordsOver64Characters) {
  // The search is quadratic in the word's length; a 64 MiB key once took 107 s and 7.2 GB.
  const std::string known(64, 'k');
  EXPECT_EQ(NearestWord(known.substr(1) + "x", {known}), known);
  EXPECT_EQ(NearestWord(known + "x", {known + "y"}), "");
  EXPECT_EQ(NearestWord(std::string(1 << 20, 'k'), {known}), "");
}

TEST(ConfigNode, EchoedKeysAndValuesAreOneShortLine) {
  const std::string long_key(1000, 'q');
  const Error key_error = ErrorOf([&] {
    const ConfigNode n =
        ConfigNode::LoadString("\"bad\\nkey\": 1\n" + long_key + ": 2\n", "k.yaml");
    n.Finish();
  });
  EXPECT_STREQ(key_error.what(), "k.yaml:1:1: bad\\nkey is not a known key");
  const Error long_error = ErrorOf([&] {
    const ConfigNode n = ConfigNode::LoadString(long_key + ": 2\n", "k.yaml");
    n.Has("seed");
    n.Finish();
  });
  EXPECT_EQ(std::string(long_error.what()),
            "k.yaml:1:1: " + long_key.substr(0, 80) + "... is not a known key; allowed: seed");

  const ConfigNode v =
      ConfigNode::LoadString("a: \"x\\ty\"\nb: " + long_key + "\nc: \"p\\nq\"\n", "v.yaml");
  EXPECT_STREQ(ErrorOf([&] { v.Get<int>("a"); }).what(),
               "v.yaml:1:4: a must be an integer, got 'x\\ty'");
  EXPECT_EQ(std::string(ErrorOf([&] { v.Get<double>("b"); }).what()),
            "v.yaml:2:4: b must be a number, got '" + long_key.substr(0, 80) + "...'");
  EXPECT_STREQ(ErrorOf([&] {
                 v.GetEnum("c", "x", {"x", "y"});
               }).what(),
               "v.yaml:3:4: c must be one of x | y, got 'p\\nq'");
}

// Issue 20: flow collections nested deeper than 64, and more than a million scalars, are refused
// before yaml-cpp tokenises the file (16 MiB of "[" took 55 s and 2.4 GB before its own depth
// limit); brackets in quoted scalars and comments do not count, and 64 levels still parse.
TEST(ConfigNode, DeepFlowNestingIsRefusedBeforeParsing) {
  try {
    ConfigNode::LoadString("a: 1\nb: " + std::string(1 << 20, '[') + "\n", "deep.yaml");
    ADD_FAILURE() << "no error for deep nesting";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "deep.yaml:2:68: YAML nesting deeper than 64 levels of [ ] or { } (no scenario "
              "nests more than 4)");
  }
  const std::string brackets(100, '[');
  const ConfigNode quoted = ConfigNode::LoadString(
      "a: \"" + brackets + "\"\nb: '" + brackets + "'\n# " + brackets + "\nc: x" + brackets + "\n",
      "q.yaml");
  EXPECT_EQ(quoted.Get<std::string>("a"), brackets);
  EXPECT_EQ(quoted.Get<std::string>("b"), brackets);
  EXPECT_EQ(quoted.Get<std::string>("c"), "x" + brackets);
  // A list of more than kMaxYamlScalars numbers (3 million of them took yaml-cpp 1.7 GB): a, 1
  // and b are the first 3 scalars, so number 999998, at column 5 + 2 x 999997, is one too many.
  std::string numbers = "a: 1\nb: [";
  for (int i = 0; i < 1000000; ++i) numbers += "1,";
  try {
    ConfigNode::LoadString(numbers + "2]\n", "many.yaml");
    ADD_FAILURE() << "no error for too many scalars";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("many.yaml:2:1999999: more than 1000000 YAML scalars", 0),
              0u)
        << e.what();
  }
  const ConfigNode deepest = ConfigNode::LoadString(
      "a: " + std::string(64, '[') + "1" + std::string(64, ']') + "\n", "ok.yaml");
  EXPECT_TRUE(deepest.Child("a").IsSequence());
}

TEST(ConfigNode, TypedReadsAndFallbacks) {
  const ConfigNode n = ConfigNode::LoadString(
      "a: 3\n"
      "b: 2.5\n"
      "c: true\n"
      "d: hello\n"
      "e: [1, 2, 3]\n"
      "f: [x, y]\n"
      "g: [0.5, 1.5]\n",
      "n.yaml");
  EXPECT_EQ(n.Get<int>("a"), 3);
  EXPECT_EQ(n.Get<uint64_t>("a"), 3u);
  EXPECT_EQ(n.Get<double>("b"), 2.5);
  EXPECT_TRUE(n.Get<bool>("c"));
  EXPECT_EQ(n.Get<std::string>("d"), "hello");
  EXPECT_EQ(n.Get<Eigen::Vector3d>("e"), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(n.Get<std::vector<std::string>>("f"), (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(n.Get<Eigen::Vector2d>("g"), Eigen::Vector2d(0.5, 1.5));
  EXPECT_EQ(n.Get<double>("missing", 7.0), 7.0);
  EXPECT_FALSE(n.GetOptional<int>("missing").has_value());
  EXPECT_EQ(n.GetOptional<int>("a").value_or(0), 3);
  EXPECT_EQ(n.Keys(), (std::vector<std::string>{"a", "b", "c", "d", "e", "f", "g"}));
  // Every key was asked for, so nothing is left over.
  EXPECT_NO_THROW(n.Finish());
}

TEST(ConfigNode, TypeErrorsNameLocationAndPath) {
  const ConfigNode n = ConfigNode::LoadString(
      "outer:\n"
      "  count: many\n"
      "  flag: yes\n"
      "  size: [1, 2]\n"
      "  n: -4\n",
      "n.yaml");
  const ConfigNode outer = n.Child("outer");
  EXPECT_STREQ(ErrorOf([&] { outer.Get<int>("count"); }).what(),
               "n.yaml:2:10: outer.count must be an integer, got 'many'");
  EXPECT_STREQ(ErrorOf([&] { outer.Get<double>("count"); }).what(),
               "n.yaml:2:10: outer.count must be a number, got 'many'");
  // Only the words true and false are booleans (not YAML 1.1's yes/no).
  EXPECT_STREQ(ErrorOf([&] { outer.Get<bool>("flag"); }).what(),
               "n.yaml:3:9: outer.flag must be true or false, got 'yes'");
  EXPECT_STREQ(ErrorOf([&] { outer.Get<Eigen::Vector3d>("size"); }).what(),
               "n.yaml:4:9: outer.size must be a list of 3 numbers, got a list of 2");
  EXPECT_STREQ(ErrorOf([&] { outer.Get<uint64_t>("n"); }).what(),
               "n.yaml:5:6: outer.n must be a non-negative integer, got '-4'");
  EXPECT_STREQ(ErrorOf([&] { outer.Get<std::string>("size"); }).what(),
               "n.yaml:4:9: outer.size must be a string, got a list");
  EXPECT_STREQ(ErrorOf([&] { n.Child("outer").Child("size").Items()[0].Get<int>("x"); }).what(),
               "n.yaml:4:10: outer.size[0] must be a map, got '1'");
  EXPECT_STREQ(ErrorOf([&] { outer.Child("count").Items(); }).what(),
               "n.yaml:2:10: outer.count must be a list, got 'many'");
}

TEST(ConfigNode, RangeChecks) {
  const ConfigNode n = ConfigNode::LoadString(
      "fov_deg: 190\n"
      "count: 12\n"
      "p: [0, -1, 2]\n"
      "mode: fsat\n",
      "r.yaml");
  EXPECT_STREQ(ErrorOf([&] { n.GetDouble("fov_deg", Range::Open(0, 180)); }).what(),
               "r.yaml:1:10: fov_deg must be in (0, 180), got 190");
  EXPECT_EQ(n.GetDouble("fov_deg", Range::Closed(0, 360)), 190.0);
  EXPECT_EQ(n.GetDouble("absent", 45.0, Range::Open(0, 180)), 45.0);
  EXPECT_STREQ(ErrorOf([&] { n.GetInt("count", 0, 0, 10); }).what(),
               "r.yaml:2:8: count must be an integer in [0, 10], got 12");
  EXPECT_STREQ(
      ErrorOf([&] { n.GetVector3("p", Eigen::Vector3d::Zero(), Range::NonNegative()); }).what(),
      "r.yaml:3:4: p components must be >= 0, got -1");
  EXPECT_STREQ(ErrorOf([&] {
                 n.GetEnum("mode", "slow", {"slow", "fast"});
               }).what(),
               "r.yaml:4:7: mode must be one of slow | fast, got 'fsat' (did you mean 'fast'?)");
  EXPECT_EQ(n.GetEnum("absent_mode", "slow", {"slow", "fast"}), "slow");
}

TEST(ConfigNode, RequiredKeys) {
  const ConfigNode n = ConfigNode::LoadString(
      "section:\n"
      "  a: 1\n"
      "empty:\n",
      "q.yaml");
  // A missing key is reported at the map that should hold it.
  EXPECT_STREQ(ErrorOf([&] { n.Child("section").Get<int>("b"); }).what(),
               "q.yaml:2:3: section.b is required");
  // A key without a value counts as absent.
  EXPECT_FALSE(n.Has("empty"));
  EXPECT_EQ(n.Get<int>("empty", 5), 5);
}

TEST(ConfigNode, FinishRejectsUnknownAndDuplicateKeys) {
  const ConfigNode n = ConfigNode::LoadString(
      "world:\n"
      "  width_m: 5\n"
      "  lenght_m: 100\n",
      "f.yaml");
  const ConfigNode world = n.Child("world");
  world.Has("length_m");
  world.Get<double>("width_m");
  EXPECT_STREQ(ErrorOf([&] { world.Finish(); }).what(),
               "f.yaml:3:3: world.lenght_m is not a known key (did you mean 'length_m'?); "
               "allowed: length_m width_m");

  const ConfigNode dup = ConfigNode::LoadString(
      "a: 1\n"
      "b: 2\n"
      "a: 3\n",
      "d.yaml");
  dup.Has("a");
  dup.Has("b");
  EXPECT_STREQ(ErrorOf([&] { dup.Finish(); }).what(), "d.yaml:3:1: a is given twice");
}

TEST(ConfigNode, FailKeyPointsAtTheValue) {
  const ConfigNode n = ConfigNode::LoadString(
      "rig:\n"
      "  mount:   vehicle\n",
      "k.yaml");
  const ConfigNode rig = n.Child("rig");
  EXPECT_STREQ(ErrorOf([&] { rig.FailKey("mount", "is wrong"); }).what(),
               "k.yaml:2:12: rig.mount is wrong");
  // An absent key is reported at its map.
  EXPECT_STREQ(ErrorOf([&] { rig.FailKey("sensors", "is missing"); }).what(),
               "k.yaml:2:3: rig.sensors is missing");
  EXPECT_STREQ(ErrorOf([&] { n.Fail("is bad"); }).what(), "k.yaml:1:1: document is bad");
  // A key written without a value is reported at the key, not at whatever follows it.
  const ConfigNode empty = ConfigNode::LoadString("world:\n  objects:\nrig: 1\n", "e.yaml");
  EXPECT_STREQ(ErrorOf([&] { empty.Child("world").FailKey("objects", "is empty"); }).what(),
               "e.yaml:2:3: world.objects is empty");
}

TEST(ConfigNode, SyntaxErrorsCarryTheLocation) {
  const Error e = ErrorOf([] {
    ConfigNode::LoadString(
        "a: 1\n"
        "b: [1, 2\n"
        "c: 3\n",
        "s.yaml");
  });
  EXPECT_EQ(e.where().file, "s.yaml");
  EXPECT_GT(e.where().line, 0);
  EXPECT_NE(e.message().find("YAML syntax error"), std::string::npos) << e.what();

  EXPECT_STREQ(ErrorOf([] { ConfigNode::LoadString("key: a: b\n", "s.yaml"); }).what(),
               "s.yaml:1:7: YAML syntax error: illegal map value");
  EXPECT_STREQ(ErrorOf([] { ConfigNode::LoadFile("/nonexistent/x.yaml"); }).what(),
               "/nonexistent/x.yaml: cannot open file");
}

TEST(ConfigNode, ItemsHaveIndexedPaths) {
  const ConfigNode n = ConfigNode::LoadString(
      "people:\n"
      "  - name: a\n"
      "  - name: b\n"
      "    extra: 1\n",
      "i.yaml");
  const std::vector<ConfigNode> items = n.Child("people").Items();
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].path(), "people[0]");
  EXPECT_EQ(items[1].path(), "people[1]");
  EXPECT_EQ(items[1].location().ToString(), "i.yaml:3:5");
  EXPECT_EQ(items[1].Get<std::string>("name"), "b");
  // Known keys are per item: asking item 0 for "extra" does not make it known in item 1.
  items[0].Has("extra");
  EXPECT_STREQ(ErrorOf([&] { items[1].Finish(); }).what(),
               "i.yaml:4:5: people[1].extra is not a known key; allowed: name");
}

}  // namespace
}  // namespace tofir::core
