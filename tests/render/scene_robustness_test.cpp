// Robustness of the scene readers and the render drivers' validation: non-finite and
// degenerate geometry refused with the file and the JSON pointer or line, strict numbers in
// .scn and OBJ files, the readers' warnings passed to the case, the meshes a scene names
// hashed into the case id, and the memory estimates of the drivers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "core/json_file.h"
#include "harness/progress.h"
#include "harness/spec.h"
#include "render/drivers/render_solvers.h"
#include "render/integrators/render.h"
#include "render/drivers/register.h"
#include "render/scene/number_text.h"
#include "render/scene/scene_io.h"

namespace lumiflow::render {
namespace {

namespace fs = std::filesystem;
const fs::path kScenes = fs::path(LUMIFLOW_SOURCE_DIR) / "experiments/scenes/render";

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("lumiflow_render_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~TempDir() { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  const fs::path& path() const { return dir_; }

 private:
  fs::path dir_;
};

std::string scene_error(const std::function<void()>& load) {
  try {
    load();
  } catch (const SceneError& e) {
    return e.what();
  }
  return "no error";
}
std::string json_error(const Json& j) {
  return scene_error([&] { parse_scene_json(j, ".", "bad.json"); });
}
std::string scn_error(const std::string& text) {
  return scene_error([&] { parse_scn(text, "x.scn"); });
}
bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const char* kMaterials = R"("materials": [{"name": "W", "type": "lambertian"}])";
Json with_objects(const std::string& objects, const std::string& lights = "[]") {
  return Json::parse("{" + std::string(kMaterials) + R"(, "objects": )" + objects + R"(, "lights": )" + lights + "}");
}
const std::string kSphere = R"([{"type": "sphere", "material": "W", "center": [0, 0, 5], "radius": 1}])";

// ---- JSON scenes ----

TEST(SceneValidation, JsonZeroDirectionsRadiiAndAreasAreRefusedByPointer) {
  // The fuzz case: a directional light of direction (0, 0, 0) normalised to NaN.
  EXPECT_EQ(json_error(with_objects(kSphere, R"([{"type": "directional", "irradiance": [1,1,1], "direction": [0,0,0]}])")),
            "bad.json: /lights/0/direction: expected a non-zero direction, got [0,0,0]");
  // So small that its squared length underflows: normalize() would divide by 0.
  EXPECT_TRUE(contains(json_error(with_objects(kSphere, R"([{"type": "directional", "irradiance": [1,1,1], "direction": [1e-200,0,0]}])")),
                       "/lights/0/direction"));
  EXPECT_TRUE(contains(json_error(with_objects(R"([{"type": "sphere", "material": "W", "center": [0,0,5], "radius": 0}])")),
                       "bad.json: /objects/0/radius: expected a positive radius"));
  EXPECT_TRUE(contains(json_error(with_objects(kSphere, R"([{"type": "area", "radiance": [1,1,1], "corner": [0,0,0], "u": [1,0,0], "v": [2,0,0]}])")),
                       "bad.json: /lights/0/v"));
  EXPECT_TRUE(contains(json_error(with_objects(R"([{"type": "parallelogram", "material": "W", "corner": [0,0,0], "u": [1,0,0], "v": [0,1,0], "normal": [0,0,0]}])")),
                       "bad.json: /objects/0/normal: expected a non-zero normal"));
}

TEST(SceneValidation, JsonNonFiniteAndOverflowingValuesAreRefusedByPointer) {
  Json j = with_objects(kSphere);
  j["objects"][0]["center"][1] = std::nan("");  // a document built in code can hold one
  EXPECT_TRUE(contains(json_error(j), "bad.json: /objects/0/center/1: expected a finite number")) << json_error(j);
  Json inf_light = with_objects(kSphere, R"([{"type": "point", "intensity": [1,1,1], "position": [0,0,0]}])");
  inf_light["lights"][0]["intensity"][0] = INFINITY;
  EXPECT_TRUE(contains(json_error(inf_light), "/lights/0/intensity/0: expected a finite number"));
  // Finite values whose sum overflows: a model translation plus the object's own.
  const Json sum = Json::parse(std::string("{") + kMaterials + R"(, "models": [{"translation": [1e308, 0, 0], "objects":
      [{"type": "sphere", "material": "W", "center": [0,0,5], "radius": 1, "translate": [1e308, 0, 0]}]}]})");
  EXPECT_TRUE(contains(json_error(sum), "/models/0/translation: expected a translation within ±1e15")) << json_error(sum);
  const Json big = with_objects(R"([{"type": "sphere", "material": "W", "center": [1e300, 0, 0], "radius": 1}])");
  EXPECT_TRUE(contains(json_error(big), "/objects/0/center: expected a centre (translated) within ±1e15")) << json_error(big);
  Json camera = with_objects(kSphere);
  camera["camera"] = Json::parse(R"({"position": [0, 0, -1e300]})");
  EXPECT_TRUE(contains(json_error(camera), "/camera/position: expected a position within ±1e15")) << json_error(camera);
  const Json tri = with_objects(R"([{"type": "triangle", "material": "W", "vertices": [[0,0,0],[1,0,0],[0,1,0]], "translate": [0, 2e15, 0]}])");
  EXPECT_TRUE(contains(json_error(tri), "/objects/0/translate: expected a translation (with the model's) within ±1e15"))
      << json_error(tri);
}

TEST(SceneValidation, SceneFileErrorsNameTheFile) {
  TempDir t;
  const fs::path bad = t.write("broken.json", "{\"objects\": [");
  EXPECT_TRUE(contains(scene_error([&] { load_scene(bad); }), bad.string())) << scene_error([&] { load_scene(bad); });
  const fs::path dir = t.path() / "a_directory.scn";
  fs::create_directories(dir);
  EXPECT_TRUE(contains(scene_error([&] { load_scene(dir); }), dir.string()));
}

// ---- .scn ----

const std::string kScnHead = "Begin Material\nMaterial W\nProp diffuseColor RGB 0.5 0.5 0.5\nEnd\n";
std::string scn_sphere(const std::string& p_line, const std::string& r_line = "R 1") {
  return kScnHead + "Begin Model\nModel M\nSphere S W\n" + p_line + "\n" + r_line + "\nEnd\n";  // P at line 8
}

TEST(ScnNumbers, MalformedNumbersAreErrorsWithFileAndLine) {
  // Each silently became 0 with the rest of its line.
  for (const char* bad : {"nan", "inf", "-inf", "1e308", "abc", "0x10", "1.5f", "1e", ".", "--1", "1.2.3"}) {
    const std::string e = scn_error(scn_sphere(std::string("P 0 ") + bad + " 5"));
    EXPECT_TRUE(contains(e, "x.scn:8: expected a number after P, got \"" + std::string(bad) + "\"")) << bad << ": " << e;
  }
  EXPECT_EQ(scn_error(scn_sphere("P 0 0")), "x.scn:8: expected 3 numbers after P, got 2");
  EXPECT_EQ(scn_error(scn_sphere("P 0 0 5 7")), "x.scn:8: expected 3 numbers after P, got more: \"7\"");
  EXPECT_TRUE(contains(scn_error(scn_sphere("P 0 0 5", "R nan")), "x.scn:9: expected a number after R"));
  EXPECT_TRUE(contains(scn_error(kScnHead + "Begin Material\nMaterial G two\nEnd\n"), "x.scn:6: expected a material type number"));
  EXPECT_TRUE(contains(scn_error("Begin Material\nMaterial W\nProp diffuseColor Colour 1 1 1\nEnd\n"),
                       "x.scn:3: expected a property type"));
}

TEST(ScnNumbers, ValidNumbersReadAsNRendererReadsThem) {
  const Scene s = parse_scn(scn_sphere("P +1 -.5 5.", "R 2e0"), "x.scn");
  ASSERT_EQ(s.spheres.size(), 1u);
  EXPECT_EQ(s.spheres[0].centre, Vec3(1.0, -0.5, 5.0));
  EXPECT_EQ(s.spheres[0].radius, 2.0);
  // Single precision, correctly rounded (0.73 → 0.7300000190734863), as `stream >> float`.
  const Scene c = parse_scn("Begin Material\nMaterial W\nProp diffuseColor RGB 0.73 1e-50 -1e-50\nEnd\n" +
                                scn_sphere("P 0 0 5").substr(kScnHead.size()),
                            "x.scn");
  EXPECT_EQ(c.materials[0].diffuse[0], static_cast<double>(0.73f));
  EXPECT_EQ(c.materials[0].diffuse[1], 0.0);
  EXPECT_TRUE(std::signbit(c.materials[0].diffuse[2]));
  std::string problem;
  EXPECT_EQ(parse_float("3.4028235e38", problem), 3.4028235e38f);
  EXPECT_FALSE(parse_float("3.5e38", problem));
}

TEST(ScnNumbers, CommaQuirkZeroesTheRestOfTheLine) {
  const Scene q = parse_scn("Begin Material\nMaterial W\nProp diffuseColor RGB 0.6 0.05,0.05\nEnd\n" +
                                scn_sphere("P 0 0 5").substr(kScnHead.size()),
                            "x.scn");
  EXPECT_EQ(q.materials[0].diffuse, Vec3(static_cast<double>(0.6f), static_cast<double>(0.05f), 0.0));
  ASSERT_EQ(q.warnings.size(), 2u);
  EXPECT_TRUE(contains(q.warnings[0], "x.scn:3: comma"));
  EXPECT_TRUE(contains(q.warnings[1], "x.scn: the scene has no light"));  // it has no Light block
  // What follows the comma is never read by NRenderer, but must still be numbers.
  EXPECT_TRUE(contains(scn_error("Begin Material\nMaterial W\nProp diffuseColor RGB 0.6, nan 1\nEnd\n"),
                       "x.scn:3: expected a number after diffuseColor, got \"nan\""));
  SceneLoadOptions no_quirk;
  no_quirk.nrenderer_comma_quirk = false;
  const Scene f = parse_scn("Begin Material\nMaterial W\nProp diffuseColor RGB 0.6, 0.05, 0.05\nEnd\n" +
                                scn_sphere("P 0 0 5").substr(kScnHead.size()),
                            "x.scn", no_quirk);
  EXPECT_EQ(f.materials[0].diffuse[2], static_cast<double>(0.05f));
}

TEST(ScnGeometry, ZeroDirectionsAndDegenerateShapesAreErrorsWithTheirLine) {
  const std::string light = kScnHead + "Begin Model\nModel M\nSphere S W\nP 0 0 5\nR 1\nEnd\nBegin Light\nDirectional Sun\nIRV 1 1 1\nD 0 0 0\nEnd\n";
  EXPECT_EQ(scn_error(light), "x.scn:14: Directional \"Sun\": needs a non-zero direction D");
  const std::string area = kScnHead + "Begin Model\nModel M\nSphere S W\nP 0 0 5\nR 1\nEnd\nBegin Light\nArea A\nIRV 1 1 1\nP 0 0 0\nU 1 0 0\nV 2 0 0\nEnd\n";
  EXPECT_TRUE(contains(scn_error(area), "x.scn:16: Area \"A\": U and V must span an area")) << scn_error(area);
  EXPECT_TRUE(contains(scn_error(scn_sphere("P 0 0 5", "R 0")), "x.scn:9: Sphere \"S\": needs a radius R > 0"));
  EXPECT_TRUE(contains(scn_error(scn_sphere("P 0 0 5", "R -2")), "x.scn:9"));
  EXPECT_TRUE(contains(scn_error(scn_sphere("P 0 0 3e38")), "x.scn:8: Sphere \"S\": P must lie within ±1e15"));
  const std::string tri = kScnHead + "Begin Model\nModel M\nTriangle T W\nV1 0 0 0\nV2 1 1 1\nV3 2 2 2\nEnd\n";
  EXPECT_EQ(scn_error(tri), "x.scn:7: degenerate triangle \"T\"");
}

TEST(ScnImporter, ShippedFilesStillReadAsBefore) {
  // The shipped .scn files pass the strict reader with the warnings they had.
  for (const char* name : {"ray_cast_cornel.scn", "path_tracing_cornel.scn", "pt_glass.scn"}) {
    const Scene s = load_scene(kScenes / name);
    ASSERT_EQ(s.warnings.size(), 1u) << name;
    EXPECT_TRUE(contains(s.warnings[0], "comma")) << name;
  }
}

// ---- OBJ ----

std::string obj_error(const TempDir& t, const std::string& text) {
  const fs::path f = t.write("m.obj", text);
  return scene_error([&] { load_obj(f, 1.0, Vec3(0.0)); });
}
const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST(ObjReader, MalformedFacesAndVerticesAreErrorsWithFileAndLine) {
  TempDir t;
  const std::string f = (t.path() / "m.obj").string();
  // Was "error: stoi".
  EXPECT_EQ(obj_error(t, kTriangle + "f a b c\n"),
            f + ":4: expected a vertex index (an integer, optionally with /texture/normal indices), got \"a\" (not an integer)");
  EXPECT_TRUE(contains(obj_error(t, kTriangle + "f 1 2 99999999999999999999\n"), f + ":4: expected a vertex index"));
  EXPECT_TRUE(contains(obj_error(t, kTriangle + "f 1 2 4\n"), f + ":4: vertex index 4 out of range (3 vertices so far"));
  EXPECT_TRUE(contains(obj_error(t, kTriangle + "f 0 1 2\n"), f + ":4: vertex index 0 out of range"));
  EXPECT_TRUE(contains(obj_error(t, kTriangle + "f -1 -2 -4\n"), f + ":4: vertex index -4 out of range"));
  EXPECT_TRUE(contains(obj_error(t, kTriangle + "f 1 2\n"), f + ":4: expected a face of at least 3 vertices"));
  EXPECT_TRUE(contains(obj_error(t, kTriangle + "f 1/x 2 3\n"), f + ":4: expected integer texture and normal indices"));
  EXPECT_TRUE(contains(obj_error(t, "v 0 0 nan\n"), f + ":1: expected a finite number, got \"nan\""));
  EXPECT_TRUE(contains(obj_error(t, "v 0 0 1e999\n"), f + ":1: expected a finite number, got \"1e999\""));
  EXPECT_TRUE(contains(obj_error(t, "v 0 0\n"), f + ":1: expected a vertex \"v x y z\""));
  EXPECT_TRUE(contains(obj_error(t, "v 0 0 1 abc\n"), f + ":1: expected a finite number, got \"abc\""));
  EXPECT_TRUE(contains(obj_error(t, "v 0 0 2e15\n"), f + ":1: a vertex outside ±1e15"));
  EXPECT_TRUE(contains(scene_error([&] { load_obj(t.path() / "missing.obj", 1.0, Vec3(0.0)); }), "missing.obj"));
}

TEST(ObjReader, IndexFormsAndDegenerateTrianglesSkippedWithAWarning) {
  TempDir t;
  const fs::path f = t.write("m.obj", "# a quad and a sliver\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n"
                                      "vt 0 0\nvn 0 0 1\nf 1/1/1 2//1 3/1\nf -5 -3 -2\ns off\ng x\nf 1 2 5\n");
  const ObjMesh m = load_obj(f, 2.0, {0, 0, 1});
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.triangles[0].v0, Vec3(0, 0, 1));
  EXPECT_EQ(m.triangles[0].e1, Vec3(2, 0, 0));  // scaled, then translated
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_EQ(m.warnings[0], f.string() + ": 1 zero-area triangle(s) skipped (the first at line 13)");
  const ObjCounts c = count_obj(f);
  EXPECT_EQ(c.vertices, 5u);
  EXPECT_EQ(c.triangles, 3u);
}

// ---- The drivers: validation, dependencies, warnings, memory ----

harness::SolverRegistry registry() {
  harness::SolverRegistry r;
  register_solvers(r);
  return r;
}

fs::path write_spec(const TempDir& t, const std::string& name, const std::string& params) {
  return t.write(name + ".json", R"({"name": ")" + name + R"(", "title": "t", "reproduces": "new", "solver": "render_image",
    "params": )" + params + R"(, "outputs": {"metrics": ["rays_total"], "images": ["image"]}})");
}

const char* kMeshScene = R"({"camera": {"width": 8, "height": 8},
  "materials": [{"name": "W", "type": "lambertian"}],
  "objects": [{"type": "sphere", "material": "W", "center": [0, 0, 5], "radius": 1},
              {"type": "mesh", "file": "m.obj", "material": "W"}]})";

TEST(RenderDrivers, AMeshIsAnInputOfTheCaseAndPartOfItsId) {
  TempDir t;
  t.write("scene.json", kMeshScene);
  t.write("m.obj", kTriangle + "f 1 2 3\n");
  const fs::path spec = write_spec(t, "mesh", R"({"scene": "scene.json", "integrator": "ray_cast"})");
  const harness::SolverRegistry reg = registry();
  auto only_case = [&] {
    const auto cases = harness::expand_cases(harness::load_experiment(spec), "quick", reg);
    EXPECT_EQ(cases.size(), 1u);
    return cases.at(0);
  };
  const harness::Case before = only_case();
  EXPECT_NE(std::find(before.dependencies.begin(), before.dependencies.end(), (t.path() / "m.obj").lexically_normal()),
            before.dependencies.end());
  t.write("m.obj", kTriangle + "v 0 0 1\nf 1 2 4\n");
  EXPECT_NE(only_case().id, before.id);  // the same spec and scene, another mesh
}

TEST(RenderDrivers, ValidationReadsTheSceneAndItsMeshes) {
  TempDir t;
  t.write("scene.json", kMeshScene);
  t.write("m.obj", kTriangle + "f a b c\n");
  const harness::SolverRegistry reg = registry();
  const fs::path spec = write_spec(t, "broken", R"({"scene": "scene.json"})");
  try {
    harness::expand_cases(harness::load_experiment(spec), "quick", reg);
    FAIL() << "a broken mesh passed validation";
  } catch (const harness::SpecError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(contains(what, (t.path() / "m.obj").string() + ":4: expected a vertex index")) << what;
    EXPECT_TRUE(contains(what, "/objects/1/file")) << what;
    EXPECT_TRUE(contains(what, "broken.json")) << what;
  }
  // A .scn problem names its line.
  t.write("zero.scn", kScnHead + "Begin Model\nModel M\nSphere S W\nP 0 0 5\nR 0\nEnd\n");
  const fs::path scn = write_spec(t, "zero", R"({"scene": "zero.scn"})");
  try {
    harness::expand_cases(harness::load_experiment(scn), "quick", reg);
    FAIL() << "a zero radius passed validation";
  } catch (const harness::SpecError& e) {
    EXPECT_TRUE(contains(e.what(), "zero.scn:9: Sphere \"S\": needs a radius R > 0")) << e.what();
  }
}

// A scene value swept from the spec: the override reaches the render (the image changes with
// the IOR, the case id too), the reference of a study renders the same overridden scene, and
// a path the scene lacks or an override of a .scn scene is an error naming the spec path.
TEST(RenderDrivers, SceneOverridesChangeTheRenderAndAreCaseParameters) {
  auto render_mean = [](const Json& overrides) {
    Json params = {{"scene", (kScenes / "whitted_cornell.json").string()}, {"integrator", "whitted"},
                   {"width", 16}, {"height", 16}};
    if (!overrides.is_null()) params["scene_overrides"] = overrides;
    ParamReader r(params);
    harness::CaseOutputs out;
    harness::Progress progress(false);
    harness::CaseContext ctx{1, 0, "quick", kScenes, out, progress};
    render_image_solver().run(r, ctx);
    // The case keeps the scene it rendered: the file with the override applied.
    const harness::UsedScene& used = out.scenes().at("scene");
    EXPECT_EQ(used.file, kScenes / "whitted_cornell.json");
    Json expected = load_json_file(kScenes / "whitted_cornell.json");
    if (!overrides.is_null()) {
      for (Json& m : expected.at("materials"))
        if (m.at("name") == "Glass") m["ior"] = overrides.at("materials").at("Glass").at("ior");
    }
    EXPECT_EQ(used.document, expected);
    EXPECT_EQ(used.overridden.empty(), overrides.is_null()) << used.overridden.dump();
    return out.metrics().at("mean_radiance");
  };
  const double as_filed = render_mean(nullptr);
  EXPECT_EQ(render_mean(Json::parse(R"({"materials": {"Glass": {"ior": 1.5}}})")), as_filed);  // the file's own value
  EXPECT_NE(render_mean(Json::parse(R"({"materials": {"Glass": {"ior": 2.0}}})")), as_filed);

  TempDir t;
  const std::string scene = (kScenes / "path_tracing_cornel.json").string();
  const fs::path spec = t.write("study.json", R"({"name": "study", "title": "t", "reproduces": "new",
    "solver": "render_vs_reference", "params": {"scene": ")" + scene + R"(", "width": 8, "height": 8, "reference_spp": 4},
    "sweep": {"scene_overrides.camera.fov_deg": [30, 40]},
    "outputs": {"metrics": ["error"]}})");
  const auto cases = harness::expand_cases(harness::load_experiment(spec), "quick", registry());
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_NE(cases[0].id, cases[1].id);
  const harness::Artifact& a = cases[0].artifacts.at("reference");
  EXPECT_EQ(a.params.at("scene_overrides"), Json::parse(R"({"camera": {"fov_deg": 30}})"));
  EXPECT_NE(a.id, cases[1].artifacts.at("reference").id);  // each override has its own reference

  auto spec_error = [&](const std::string& name, const std::string& params) {
    try {
      harness::expand_cases(harness::load_experiment(write_spec(t, name, params)), "quick", registry());
    } catch (const harness::SpecError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string m = spec_error("typo", R"({"scene": ")" + scene + R"(", "scene_overrides": {"camera": {"fov": 30}}})");
  EXPECT_TRUE(contains(m, "/params/scene_overrides/camera/fov")) << m;
  EXPECT_TRUE(contains(m, "has no value at /camera/fov")) << m;
  m = spec_error("scn", R"({"scene": ")" + (kScenes / "ray_cast_cornel.scn").string() +
                            R"(", "scene_overrides": {"camera": {"fov_deg": 30}}})");
  EXPECT_TRUE(contains(m, "/params/scene_overrides: expected a .json scene to override")) << m;
}

TEST(RenderDrivers, ImporterWarningsReachTheCaseOutputs) {
  const Json params = {{"scene", (kScenes / "ray_cast_cornel.scn").string()}, {"integrator", "ray_cast"},
                       {"width", 4}, {"height", 4}};
  ParamReader r(params);
  harness::CaseOutputs out;
  harness::Progress progress(false);
  harness::CaseContext ctx{1, 0, "quick", kScenes, out, progress};
  render_image_solver().run(r, ctx);
  ASSERT_EQ(out.warnings().size(), 1u);
  EXPECT_TRUE(contains(out.warnings()[0], "ray_cast_cornel.scn:12: comma")) << out.warnings()[0];
}

TEST(RenderDrivers, MemoryEstimatesNameTheirKeys) {
  TempDir t;
  t.write("scene.json", kMeshScene);
  t.write("m.obj", kTriangle + "f 1 2 3\n");
  auto estimate = [&](const Json& params, const harness::SolverInfo& solver) {
    ParamReader r(params, "", t.path());
    solver.validate(r);
    return r.memory_estimate();
  };
  const MemoryEstimate image = estimate({{"scene", "scene.json"}, {"width", 1000}, {"height", 500}, {"spp", 4}},
                                        render_image_solver());
  const MemoryEstimate::Item* big = image.largest();
  ASSERT_NE(big, nullptr);
  EXPECT_EQ(big->pointer, "/width");
  EXPECT_DOUBLE_EQ(big->bytes, 3.5 * 1000 * 500 * 3 * 4);  // mean, variance, the written output
  bool mesh = false;
  for (const auto& item : image.items)
    if (item.pointer == "/objects/1/file") {
      mesh = true;
      EXPECT_EQ(item.file, (t.path() / "scene.json").lexically_normal());
      EXPECT_GT(item.bytes, 300.0);
    }
  EXPECT_TRUE(mesh);
  // The scene's camera gives the size: the estimate names the scene.
  EXPECT_EQ(estimate({{"scene", "scene.json"}, {"integrator", "ray_cast"}}, render_image_solver()).largest()->pointer,
            "/scene");
  const MemoryEstimate fresnel = estimate({{"samples", 1 << 20}}, fresnel_curve_solver());
  EXPECT_EQ(fresnel.largest()->pointer, "/samples");
  EXPECT_GT(fresnel.total(), 100e6);  // about 212 bytes a sample, measured
  EXPECT_THROW(estimate({{"samples", (1 << 20) + 1}}, fresnel_curve_solver()), ParamError);
}

TEST(RenderDrivers, RouletteSettingIsReadWhole) {
  auto rr_error = [](const std::string& rr) {
    const Json params = {{"scene", (kScenes / "path_tracing_cornel.json").string()}, {"integrator", "path"}, {"rr", rr}};
    ParamReader r(params);
    try {
      roulette_study_solver().validate(r);
    } catch (const ParamError& e) {
      return e.pointer();
    }
    return std::string("no error");
  };
  EXPECT_EQ(rr_error("uncompensated:1e-4"), "no error");
  EXPECT_EQ(rr_error("throughput:3"), "no error");
  EXPECT_EQ(rr_error("uncompensated:0.5abc"), "/rr");      // stod read 0.5 and ignored the rest
  EXPECT_EQ(rr_error("fixed:nan"), "/rr");
  EXPECT_EQ(rr_error("throughput:1e10"), "/rr");  // was cast to int
  EXPECT_EQ(rr_error("throughput:2.5"), "/rr");
}

}  // namespace
}  // namespace lumiflow::render
