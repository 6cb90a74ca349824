// The shipped JSON scenes conform to experiments/scenes/render/scene.schema.json.
#include <gtest/gtest.h>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include <filesystem>
#include <fstream>

#include "core/param_reader.h"

namespace lumiflow::render {
namespace {

const std::filesystem::path kScenes = std::filesystem::path(LUMIFLOW_SOURCE_DIR) / "experiments/scenes/render";

Json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return Json::parse(in);
}

bool conforms(const Json& schema_json, const Json& doc, std::string& why) {
  valijson::Schema schema;
  valijson::SchemaParser parser;
  valijson::adapters::NlohmannJsonAdapter sa(schema_json);
  parser.populateSchema(sa, schema);
  valijson::Validator v(valijson::Validator::kStrongTypes);
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter da(doc);
  if (v.validate(schema, da, &results)) return true;
  valijson::ValidationResults::Error e;
  while (results.popError(e)) why += e.description + "; ";
  return false;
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
