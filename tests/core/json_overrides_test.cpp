#include "core/json_overrides.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace lumiflow {
namespace {

Json scene() {
  return Json::parse(R"({
    "materials": [{"name": "White", "diffuse": [0.7, 0.7, 0.7]}, {"name": "Glass", "ior": 1.5}],
    "sources": [{"temperature": 1.0, "box": [0, 1]}, {"temperature": 3.0}],
    "camera": {"fov_deg": 40}
  })");
}

// The ParamError message of applying `overrides`, or "" when it applies.
std::string error_of(const Json& overrides) {
  Json s = scene();
  try {
    apply_json_overrides(s, overrides, "/scene_overrides", "the scene s.json");
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(JsonOverrides, ReplaceValuesByKeyIndexOrName) {
  Json s = scene();
  apply_json_overrides(s, Json::parse(R"({"materials": {"Glass": {"ior": 2}}, "sources": {"1": {"temperature": 5.5}},
                                          "camera": {"fov_deg": 60}})"), "/scene_overrides", "s");
  EXPECT_EQ(s["materials"][1]["ior"], 2);
  EXPECT_EQ(s["materials"][0]["diffuse"][0], 0.7);  // untouched
  EXPECT_EQ(s["sources"][1]["temperature"], 5.5);
  EXPECT_EQ(s["sources"][0]["temperature"], 1.0);
  EXPECT_EQ(s["camera"]["fov_deg"], 60);
  // A whole array value is replaced as one value.
  apply_json_overrides(s, Json::parse(R"({"materials": {"White": {"diffuse": [0.1, 0.2, 0.3]}}})"), "", "s");
  EXPECT_EQ(s["materials"][0]["diffuse"], Json::parse("[0.1, 0.2, 0.3]"));
}

TEST(JsonOverrides, AnAbsentPathIsAnErrorNamingTheOverride) {
  std::string m = error_of(Json::parse(R"({"materials": {"Glas": {"ior": 2}}})"));
  EXPECT_NE(m.find("/scene_overrides/materials/Glas"), std::string::npos) << m;
  EXPECT_NE(m.find("the scene s.json has no value at /materials/Glas"), std::string::npos) << m;
  EXPECT_NE(m.find("name an index or the \"name\""), std::string::npos) << m;
  m = error_of(Json::parse(R"({"sources": {"2": {"temperature": 1}}})"));
  EXPECT_NE(m.find("/scene_overrides/sources/2"), std::string::npos) << m;
  m = error_of(Json::parse(R"({"camera": {"fov": 50}})"));
  EXPECT_NE(m.find("has no value at /camera/fov"), std::string::npos) << m;
}

TEST(JsonOverrides, AValueOfAnotherTypeIsAnError) {
  const std::string m = error_of(Json::parse(R"({"materials": {"Glass": {"ior": "high"}}})"));
  EXPECT_NE(m.find("/scene_overrides/materials/Glass/ior"), std::string::npos) << m;
  EXPECT_NE(m.find("expected a value like 1.5"), std::string::npos) << m;
  // Replacing an object by a number would drop the object's keys silently.
  EXPECT_NE(error_of(Json::parse(R"({"camera": 3})")).find("expected a value like"), std::string::npos);
  EXPECT_NE(error_of(Json::parse("[1]")).find("expected an object"), std::string::npos);
  EXPECT_EQ(error_of(Json::parse(R"({"materials": {"Glass": {"ior": 2}}})")), "");  // an integer for a number is fine
}

// What was replaced comes back as JSON pointers into the document, array items by index also
// where the override names one by "name", so that a manifest can say exactly what changed.
TEST(JsonOverrides, ReturnTheReplacedValuesByPointer) {
  Json s = scene();
  const Json replaced = apply_json_overrides(
      s, Json::parse(R"({"materials": {"Glass": {"ior": 2}}, "sources": {"1": {"temperature": 5.5}},
                         "camera": {"fov_deg": 60}})"), "/scene_overrides", "s");
  EXPECT_EQ(replaced, Json::parse(R"({"/materials/1/ior": 2, "/sources/1/temperature": 5.5, "/camera/fov_deg": 60})"));
  for (const auto& [pointer, value] : replaced.items()) EXPECT_EQ(s.at(Json::json_pointer(pointer)), value) << pointer;
  EXPECT_TRUE(apply_json_overrides(s, Json::object(), "", "s").empty());
}

// A file read with its overrides: the file's document with the values replaced, and errors
// that name the file.
TEST(JsonOverrides, LoadAFileWithItsOverrides) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("lumiflow_overrides_" + std::to_string(::getpid()) + ".json");
  std::ofstream(file) << scene().dump();
  const OverriddenJson loaded =
      load_json_with_overrides(file, Json::parse(R"({"sources": {"0": {"temperature": 2}}})"), "/params/scene_overrides");
  Json expected = scene();
  expected["sources"][0]["temperature"] = 2;
  EXPECT_EQ(loaded.document, expected);
  EXPECT_EQ(loaded.overridden, Json::parse(R"({"/sources/0/temperature": 2})"));
  try {
    load_json_with_overrides(file, Json::parse(R"({"source": {"0": {"temperature": 2}}})"), "/params/scene_overrides");
    ADD_FAILURE() << "a misspelt path was accepted";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.pointer(), "/params/scene_overrides/source") << e.what();
    EXPECT_NE(std::string(e.what()).find("the scene " + file.string() + " has no value at /source"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace lumiflow
