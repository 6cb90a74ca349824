// The parameter documentation a documenting ParamReader records (core/param_docs.h).
#include <gtest/gtest.h>

#include <algorithm>

#include "core/param_docs.h"
#include "core/param_reader.h"

namespace lumiflow {
namespace {

enum class Mode { Fast, Exact };
const std::vector<std::pair<std::string, Mode>> kModes = {{"fast", Mode::Fast}, {"exact", Mode::Exact}};

constexpr ParamDoc kExampleDocs[] = {
    {"spp", "", "samples per pixel"},
    {"dt", "s", "time step"},
    {"mode", "", "how it is computed"},
    {"scene", "", "the scene file"},
    {"origin", "m", "where it starts"},
    {"times", "s", "when frames are written"},
    {"blocks", "", "fluid blocks"},
    {"blocks[].lo", "m", "a block's lower corner"},
    {"camera", "", "the camera"},
    {"camera.fov", "deg", "vertical field of view"},
};

struct ExampleParams {
  int spp = 16;
  double dt = 0.002;
  Mode mode = Mode::Exact;
  std::filesystem::path scene;
  Vec<3, double> origin{1.0, 2.0, 3.0};
  std::vector<double> times;
  std::vector<Vec<2, double>> blocks;
  double fov = 40.0;

  void read(ParamReader& r) {
    r.document(kExampleDocs);
    r.require_path("scene", scene);
    r.get_in("spp", spp, 1, 4096).get("dt", dt).get_enum("mode", mode, kModes).get("origin", origin);
    r.get("times", times);
    r.check("dt", dt > 0, "a positive time step");
    for (ParamReader& b : r.children("blocks")) {
      Vec<2, double> lo{0.0, 0.0};
      b.require("lo", lo);
      b.finish();
      blocks.push_back(lo);
    }
    if (r.has("camera") || r.documenting()) {
      ParamReader c = r.child("camera");
      c.get("fov", fov);
      c.finish();
    }
    r.estimate_memory("spp", 1e30, "more than any machine has");
    r.finish();
  }
};

const DocumentedParam& param(const std::vector<DocumentedParam>& all, const std::string& key) {
  auto it = std::find_if(all.begin(), all.end(), [&](const DocumentedParam& p) { return p.key == key; });
  if (it == all.end()) throw std::runtime_error("no documented key " + key);
  return *it;
}

TEST(ParamDocs, RecordsTypeDefaultBoundsChoicesUnitAndText) {
  ParamDocRecorder docs;
  ParamReader r = ParamReader::for_documentation(docs);
  ExampleParams p;
  p.read(r);  // no scene is demanded, the memory estimate is not checked
  EXPECT_TRUE(docs.problems().empty());
  const auto all = docs.params();
  EXPECT_EQ(all.front().key, "scene");  // in the order read

  const DocumentedParam& spp = param(all, "spp");
  EXPECT_EQ(spp.type, "integer");
  EXPECT_EQ(spp.default_value, "16");
  EXPECT_EQ(spp.constraints, std::vector<std::string>{"[1, 4096]"});
  EXPECT_EQ(spp.text, "samples per pixel");
  EXPECT_FALSE(spp.required);

  const DocumentedParam& dt = param(all, "dt");
  EXPECT_EQ(dt.type, "number");
  EXPECT_EQ(dt.default_value, "0.002");
  EXPECT_EQ(dt.unit, "s");
  EXPECT_EQ(dt.constraints, std::vector<std::string>{"a positive time step"});

  const DocumentedParam& mode = param(all, "mode");
  EXPECT_EQ(mode.type, "choice");
  EXPECT_EQ(mode.default_value, "\"exact\"");
  EXPECT_EQ(mode.constraints, std::vector<std::string>{"one of \"fast\", \"exact\""});

  const DocumentedParam& scene = param(all, "scene");
  EXPECT_EQ(scene.type, "file");
  EXPECT_TRUE(scene.required);
  EXPECT_EQ(scene.default_value, "");

  EXPECT_EQ(param(all, "origin").type, "3 numbers");
  EXPECT_EQ(param(all, "origin").default_value, "[1.0,2.0,3.0]");
  EXPECT_EQ(param(all, "times").type, "list of numbers");
  EXPECT_EQ(param(all, "times").default_value, "");

  // Keys of list elements and nested objects are reached with their own pointers.
  EXPECT_EQ(param(all, "blocks").type, "list of objects");
  EXPECT_EQ(param(all, "blocks[].lo").type, "2 numbers");
  EXPECT_TRUE(param(all, "blocks[].lo").required);
  EXPECT_EQ(param(all, "blocks[].lo").unit, "m");
  EXPECT_EQ(param(all, "camera.fov").unit, "deg");
  EXPECT_EQ(param(all, "camera.fov").default_value, "40.0");
}

TEST(ParamDocs, ReportsKeysReadWithoutEntryAndEntriesNeverRead) {
  constexpr ParamDoc kStale[] = {{"spp", "", "samples per pixel"}, {"old_key", "", "removed long ago"}};
  ParamDocRecorder docs;
  ParamReader r = ParamReader::for_documentation(docs);
  r.document(kStale);
  int spp = 1, depth = 4;
  r.get("spp", spp).get("depth", depth);
  const auto problems = docs.problems();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0], "key \"depth\" is read but not documented");
  EXPECT_EQ(problems[1], "documented key \"old_key\" is never read");
}

TEST(ParamDocs, AnEntryWithoutTextIsAProblem) {
  constexpr ParamDoc kBlank[] = {{"spp", "", ""}};
  ParamDocRecorder docs;
  ParamReader r = ParamReader::for_documentation(docs);
  r.document(kBlank);
  int spp = 1;
  r.get("spp", spp);
  ASSERT_EQ(docs.problems().size(), 1u);
  EXPECT_EQ(docs.problems()[0], "documented key \"spp\" has no description");
}

TEST(ParamDocs, AnOrdinaryReaderStillDemandsAndChecks) {
  // Documenting changes nothing for a reader made the ordinary way.
  const Json empty = Json::object();
  ParamReader r(empty);
  ExampleParams p;
  EXPECT_FALSE(r.documenting());
  EXPECT_THROW(p.read(r), ParamError);  // scene is required
  const Json bad = Json::parse(R"({"dt": -1})");
  ParamReader b(bad);
  double dt = 1;
  b.get("dt", dt);
  EXPECT_THROW(b.check("dt", dt > 0, "a positive time step"), ParamError);
}

TEST(ParamDocs, ACheckBeforeTheReadKeepsTheTypeAndDefaultOfTheRead) {
  constexpr ParamDoc kDocs[] = {{"nee", "", "next-event estimation"}};
  ParamDocRecorder docs;
  ParamReader r = ParamReader::for_documentation(docs);
  r.document(kDocs);
  r.check("nee", !r.has("nee"), "no nee (the estimator sets it)");
  bool nee = true;
  r.get("nee", nee);
  const auto all = docs.params();
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].type, "bool");
  EXPECT_EQ(all[0].default_value, "true");
  EXPECT_EQ(all[0].constraints, std::vector<std::string>{"no nee (the estimator sets it)"});
}

TEST(ParamDocs, DisplayKeys) {
  EXPECT_EQ(ParamDocRecorder::display_key("/spacing"), "spacing");
  EXPECT_EQ(ParamDocRecorder::display_key("/camera/fov_deg"), "camera.fov_deg");
  EXPECT_EQ(ParamDocRecorder::display_key("/blocks/*/lo"), "blocks[].lo");
  EXPECT_EQ(ParamDocRecorder::display_key("/a~1b"), "a/b");
}

}  // namespace
}  // namespace lumiflow
