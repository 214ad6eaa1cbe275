// Tests of the sensor presets in assets/sensors/ and of scenario overrides.
#include "sensor_models/rig/sensor_preset.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/math.h"
#include "core/paths.h"

namespace tofir::sensors {
namespace {

// Runs `f`, expects a core::Error whose message contains `needle` and whose location is
// file:line:col of `line` and `column` (when line > 0).
template <typename F>
void ExpectError(F f, const std::string& needle, int line = 0, int column = 0) {
  try {
    f();
    ADD_FAILURE() << "expected core::Error containing '" << needle << "'";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    if (line > 0) {
      EXPECT_EQ(e.where().line, line) << e.what();
      EXPECT_EQ(e.where().column, column) << e.what();
    }
  }
}

TEST(SensorPresetTest, ShippedPresetsLoad) {
  const std::vector<std::string> names = SensorPresetNames();
  for (const char* model : {"flir_a300", "kinect_v1", "sr3100", "sr4000"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), model), names.end()) << model;
  }
  for (const std::string& model : names) EXPECT_NO_THROW(LoadSensorPreset(model)) << model;

  const SensorPreset sr4000 = LoadSensorPreset("sr4000");
  EXPECT_EQ(sr4000.type, "tof");
  EXPECT_EQ(sr4000.intrinsics.width, 176);
  EXPECT_EQ(sr4000.intrinsics.height, 144);
  EXPECT_NEAR(sr4000.intrinsics.fx, 88 / std::tan(core::DegToRad(21.8)), 1e-9);
  EXPECT_NEAR(sr4000.intrinsics.cx, 87.5, 1e-12);
  EXPECT_DOUBLE_EQ(sr4000.Number("modulation_mhz"), 30);
  // Unambiguous range c / (2 f) = 4.997 m at 30 MHz (docs/references.md).
  EXPECT_NEAR(core::kSpeedOfLight_mps / (2 * sr4000.Number("modulation_mhz") * 1e6), 4.997, 1e-3);
  EXPECT_EQ(sr4000.Numbers("modulation_choices_mhz"), (std::vector<double>{29, 30, 31}));
  EXPECT_DOUBLE_EQ(sr4000.rate_hz, 30);

  const SensorPreset sr3100 = LoadSensorPreset("sr3100");
  EXPECT_NEAR(core::kSpeedOfLight_mps / (2 * sr3100.Number("modulation_mhz") * 1e6), 7.495, 1e-3);
  EXPECT_NEAR(2 * core::RadToDeg(std::atan(88 / sr3100.intrinsics.fx)), 47.5, 1e-9);

  // FLIR A300: f = 722 px for 25 deg over 320 px (docs/references.md).
  const SensorPreset flir = LoadSensorPreset("flir_a300");
  EXPECT_EQ(flir.type, "thermal");
  EXPECT_NEAR(flir.intrinsics.fx, 721.7, 0.1);
  EXPECT_EQ(flir.Text("output_mode"), "radiometric");
  EXPECT_EQ(flir.Numbers("band_um"), (std::vector<double>{7.5, 13.0}));

  // Kinect v1: the field of view is written from f = 580 px.
  const SensorPreset kinect = LoadSensorPreset("kinect_v1");
  EXPECT_EQ(kinect.type, "structured_light");
  EXPECT_NEAR(kinect.intrinsics.fx, 580, 0.01);
  EXPECT_NEAR(kinect.intrinsics.fy, 580, 0.01);
  EXPECT_DOUBLE_EQ(kinect.Number("baseline_m"), 0.075);
}

// The shipped SR4000 preset as text, the base of the malformed variants below.
std::string Sr4000Text() {
  std::ifstream in(core::AssetPath("sensors/sr4000.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

SensorPreset FromString(const std::string& text) {
  return ReadSensorPreset(core::ConfigNode::LoadString(text, "test.yaml"), "test");
}

// 1-based line and column of byte offset `pos` in `text`.
std::pair<int, int> LineColumn(const std::string& text, std::size_t pos) {
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
  const std::size_t start = text.rfind('\n', pos == 0 ? 0 : pos - 1);
  const int column = static_cast<int>(pos - (start == std::string::npos ? 0 : start + 1)) + 1;
  return {line, column};
}

// Replaces the first `from` (which must occur) by `to`; returns the text and the location of the
// replacement's start plus `offset` characters.
std::pair<std::string, std::pair<int, int>> Replace(const std::string& text,
                                                    const std::string& from, const std::string& to,
                                                    int offset) {
  const std::size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  std::string out = text;
  out.replace(pos, from.size(), to);
  return {out, LineColumn(out, pos + offset)};
}

TEST(SensorPresetTest, StrictReading) {
  const std::string base = Sr4000Text();
  EXPECT_NO_THROW(FromString(base));
  // An unknown key, with the nearest known key suggested, at its line and column.
  {
    const std::string text = base + "modulaton_mhz: 20\n";
    const auto [line, column] = LineColumn(text, base.size());
    ExpectError([&] { FromString(text); }, "did you mean 'modulation_mhz'", line, column);
  }
  // A missing key.
  {
    const auto [text, at] = Replace(base, "adc_bits:", "# adc_bits:", 0);
    ExpectError([&] { FromString(text); }, "adc_bits is required");
  }
  // Wrong list length: distortion needs five numbers; the error points at the value.
  {
    const auto [text, at] =
        Replace(base, "distortion: [0, 0, 0, 0, 0]", "distortion: [0, 0, 0]", 12);
    ExpectError([&] { FromString(text); }, "distortion must be a list of 5 numbers", at.first,
                at.second);
  }
  // Out of range.
  {
    const auto [text, at] = Replace(base, "hfov_deg: 43.6", "hfov_deg: 190", 10);
    ExpectError([&] { FromString(text); }, "(0, 180), got 190", at.first, at.second);
  }
  // An integer key given a fraction.
  {
    const auto [text, at] = Replace(base, "width_px: 176", "width_px: 176.5", 10);
    ExpectError([&] { FromString(text); }, "width_px must be an integer", at.first, at.second);
  }
  // A number given text.
  {
    const auto [text, at] = Replace(base, "modulation_mhz: 30", "modulation_mhz: fast", 16);
    ExpectError([&] { FromString(text); }, "modulation_mhz must be a number", at.first, at.second);
  }
  // An unknown type.
  {
    const auto [text, at] = Replace(base, "type: tof", "type: lidar", 6);
    ExpectError([&] { FromString(text); }, "type must be one of", at.first, at.second);
  }
}

core::OverrideValue Numbers(std::vector<double> v, int line = 12, int column = 7) {
  core::OverrideValue o;
  o.numbers = std::move(v);
  o.where = core::Location{"scenario.yaml", line, column};
  return o;
}

core::OverrideValue Text(std::string t, int line = 12, int column = 7) {
  core::OverrideValue o;
  o.text = std::move(t);
  o.is_text = true;
  o.where = core::Location{"scenario.yaml", line, column};
  return o;
}

TEST(SensorPresetTest, Overrides) {
  SensorPreset p = LoadSensorPreset("sr4000");
  ApplyOverrides({{"modulation_mhz", Numbers({15})},
                  {"hfov_deg", Numbers({60})},
                  {"distortion", Numbers({-0.2, 0.05, 0, 0, 0})}},
                 "tof", &p);
  EXPECT_DOUBLE_EQ(p.Number("modulation_mhz"), 15);
  // The intrinsics follow the overridden camera keys.
  EXPECT_NEAR(p.intrinsics.fx, 88 / std::tan(core::DegToRad(30)), 1e-9);
  EXPECT_DOUBLE_EQ(p.intrinsics.distortion[0], -0.2);
  EXPECT_EQ(p.parameters.at("modulation_mhz").where.file, "scenario.yaml");

  SensorPreset q = LoadSensorPreset("sr4000");
  // Unknown key: at the override's location, with a suggestion.
  ExpectError(
      [&] {
        ApplyOverrides({{"modulation_mz", Numbers({15}, 14, 9)}}, "tof", &q);
      },
      "'modulation_mz' is not a parameter of this model (did you mean 'modulation_mhz'?)", 14, 9);
  // A key of another sensor type is not a key of this preset.
  ExpectError(
      [&] {
        ApplyOverrides({{"netd_k", Numbers({0.05})}}, "tof", &q);
      },
      "'netd_k' is not a parameter");
  // Wrong arity.
  ExpectError(
      [&] {
        ApplyOverrides({{"distortion", Numbers({0.1, 0.2})}}, "tof", &q);
      },
      "distortion must be a list of 5 numbers, got 2 numbers", 12, 7);
  ExpectError(
      [&] {
        ApplyOverrides({{"modulation_mhz", Numbers({15, 30})}}, "tof", &q);
      },
      "modulation_mhz must be a number, got 2 numbers");
  // Wrong type and range.
  ExpectError(
      [&] {
        ApplyOverrides({{"modulation_mhz", Text("fast")}}, "tof", &q);
      },
      "modulation_mhz must be a number, got 'fast'");
  ExpectError([&] { ApplyOverrides({{"vfov_deg", Numbers({0})}}, "tof", &q); }, "(0, 180), got 0");
  ExpectError(
      [&] {
        ApplyOverrides({{"type", Text("thermal")}}, "tof", &q);
      },
      "type cannot be overridden");
  SensorPreset flir = LoadSensorPreset("flir_a300");
  ExpectError(
      [&] {
        ApplyOverrides({{"output_mode", Text("relativ")}}, "ir", &flir);
      },
      "did you mean 'relative'");
  ApplyOverrides({{"output_mode", Text("relative")}}, "ir", &flir);
  EXPECT_EQ(flir.Text("output_mode"), "relative");
}

TEST(SensorPresetTest, PresetForSensor) {
  core::SensorConfig s;
  s.name = "tof";
  s.model = "sr4000";
  s.rate_hz = 15;
  s.overrides["integration_time_s"] = Numbers({0.004});
  const SensorPreset p = PresetForSensor(s);
  EXPECT_DOUBLE_EQ(p.rate_hz, 15);
  EXPECT_DOUBLE_EQ(p.Number("integration_time_s"), 0.004);

  core::SensorConfig bad;
  bad.name = "tof";
  bad.model = "sr4001";
  bad.where = core::Location{"scenario.yaml", 20, 7};
  ExpectError([&] { PresetForSensor(bad); }, "unknown sensor model 'sr4001' (did you mean", 20, 7);
  bad.model = "../sensors/sr4000";
  ExpectError([&] { PresetForSensor(bad); }, "unknown sensor model", 20, 7);
}

}  // namespace
}  // namespace tofir::sensors
