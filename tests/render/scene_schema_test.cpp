// The shipped JSON scenes conform to experiments/scenes/render/scene.schema.json.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/param_reader.h"
#include "harness/spec.h"

namespace lumiflow::render {
namespace {

const std::filesystem::path kScenes = std::filesystem::path(LUMIFLOW_SOURCE_DIR) / "experiments/scenes/render";

Json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return Json::parse(in);
}

bool conforms(const Json& schema, const Json& doc, std::string& why) {
  try {
    harness::validate_against_schema(doc, schema, "scene.schema.json", "scene");
    return true;
  } catch (const harness::SpecError& e) {
    why = e.what();
    return false;
  }
}

TEST(SceneSchema, ShippedScenesConform) {
  const Json schema = read_json(kScenes / "scene.schema.json");
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kScenes)) {
    if (entry.path().extension() != ".json" || entry.path().filename() == "scene.schema.json") continue;
    std::string why;
    EXPECT_TRUE(conforms(schema, read_json(entry.path()), why)) << entry.path() << ": " << why;
    ++n;
  }
  EXPECT_GE(n, 4);
  std::string why;
  EXPECT_FALSE(conforms(schema, Json::parse(R"({"materials": [{"name": "G", "type": "dielectric", "ior": 0}]})"), why));
  EXPECT_FALSE(conforms(schema, Json::parse(R"({"objects": [{"type": "sphere", "material": "W", "centre": [0, 0, 0]}]})"), why));
}

}  // namespace
}  // namespace lumiflow::render
