// Scene reading: the shipped scenes, the .scn importer and its comma quirk, strict errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "render/integrators/render.h"
#include "render/scene/scene_io.h"

namespace lumiflow::render {
namespace {

const std::filesystem::path kScenes = std::filesystem::path(LUMIFLOW_SOURCE_DIR) / "experiments/scenes/render";

std::string error_of(const std::string& text) {
  try {
    parse_scene_json(Json::parse(text), ".", "bad.json");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

const char* kBase = R"({"materials": [{"name": "W", "type": "lambertian"}, {"name": "G", "type": "dielectric", "ior": 1.5}],
  "objects": [%s]})";

std::string with_object(const std::string& obj, const std::string& base = kBase) {
  const auto at = base.find("%s");
  return base.substr(0, at) + obj + base.substr(at + 2);
}

TEST(SceneJson, ShippedScenesLoad) {
  for (const char* name : {"ray_cast_cornel.json", "path_tracing_cornel.json", "pt_glass.json", "whitted_cornell.json"}) {
    Scene s = load_scene(kScenes / name);
    s.prepare();
    EXPECT_GE(s.primitives.size(), 10u) << name;
    EXPECT_EQ(s.camera.width, 500);
    EXPECT_EQ(s.camera.fov_deg, 40.0);
  }
  Scene w = load_scene(kScenes / "whitted_cornell.json");
  w.prepare();
  EXPECT_TRUE(w.features().dielectric);
  EXPECT_TRUE(w.features().specular);
  Scene p = load_scene(kScenes / "path_tracing_cornel.json");
  p.prepare();
  EXPECT_FALSE(p.features().dielectric);
  EXPECT_FALSE(p.features().specular);
  EXPECT_EQ(p.area_lights.size(), 1u);
  EXPECT_DOUBLE_EQ(p.area_lights[0].shape.area(), 14400.0);
}

TEST(SceneJson, ClearErrorsNameTheFileAndField) {
  EXPECT_EQ(error_of(with_object(R"({"type": "sphere", "material": "Nope", "center": [0,0,0], "radius": 1})")),
            "bad.json: /objects/0/material: no material named \"Nope\" (defined: W, G)");
  const std::string degenerate = error_of(with_object(R"({"type": "triangle", "material": "W", "vertices": [[0,0,0],[1,1,1],[2,2,2]]})"));
  EXPECT_NE(degenerate.find("bad.json: /objects/0/vertices"), std::string::npos) << degenerate;
  EXPECT_NE(degenerate.find("degenerate"), std::string::npos) << degenerate;
  const std::string ior = error_of(R"({"materials": [{"name": "G", "type": "dielectric", "ior": 0}], "objects": []})");
  EXPECT_NE(ior.find("bad.json: /materials/0/ior"), std::string::npos) << ior;
  const std::string neg_r = error_of(with_object(R"({"type": "sphere", "material": "W", "center": [0,0,0], "radius": -1})"));
  EXPECT_NE(neg_r.find("/objects/0/radius"), std::string::npos) << neg_r;
  const std::string typo = error_of(with_object(R"({"type": "sphere", "material": "W", "centre": [0,0,0], "radius": 1})"));
  EXPECT_NE(typo.find("/objects/0/center"), std::string::npos) << typo;  // required key missing
  const std::string unknown = error_of(with_object(R"({"type": "sphere", "material": "W", "center": [0,0,0], "radius": 1, "colour": 1})"));
  EXPECT_NE(unknown.find("/objects/0/colour: unknown key"), std::string::npos) << unknown;
  const std::string missing_mat = error_of(R"({"objects": [{"type": "sphere", "center": [0,0,0], "radius": 1}]})");
  EXPECT_NE(missing_mat.find("/objects/0/material: required key is missing"), std::string::npos) << missing_mat;
}

TEST(SceneJson, ObjMeshesAndDirectionalLights) {
  const auto dir = std::filesystem::temp_directory_path() / "lumiflow_render_scene_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream obj(dir / "quad.obj");
    obj << "# a unit quad in z = 0\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  }
  const Json j = Json::parse(R"({"materials": [{"name": "W", "type": "lambertian", "diffuse": [0.5, 0.5, 0.5]}],
    "objects": [{"type": "mesh", "file": "quad.obj", "material": "W", "scale": 2, "translate": [0, 0, 5]}],
    "lights": [{"type": "directional", "irradiance": [2, 2, 2], "direction": [0, 0, 1]}]})");
  Scene s = parse_scene_json(j, dir, "mesh.json");
  s.prepare();
  ASSERT_EQ(s.triangles.size(), 2u);  // the quad, fan-triangulated
  SurfaceHit h;
  ASSERT_TRUE(s.intersect({{1.5, 1.5, 0}, {0, 0, 1}}, 0.0, kInfinity, h));  // scaled ×2, moved to z = 5
  EXPECT_DOUBLE_EQ(h.t, 5.0);
  // Whitted: k_d (N·L) E with L = −direction, seen from the lit side.
  WhittedParams p;
  Rng rng(1);
  RayCounts c;
  const Vec3 L = whitted_radiance(s, {{1.5, 1.5, 0}, {0, 0, 1}}, p, rng, c);
  EXPECT_NEAR(L[0], 0.5 * 1.0 * 2.0, 1e-12);
  EXPECT_EQ(c.shadow, 1);
  // A missing OBJ names the field.
  const Json bad = Json::parse(R"({"materials": [{"name": "W", "type": "lambertian"}],
    "objects": [{"type": "mesh", "file": "nope.obj", "material": "W"}]})");
  try {
    parse_scene_json(bad, dir, "mesh.json");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("mesh.json: /objects/0/file"), std::string::npos) << e.what();
  }
}

TEST(RenderSettings, NegativeDepthIsRejectedByName) {
  const Json j = Json::parse(R"({"integrator": "whitted", "max_depth": -1})");
  ParamReader r(j);
  RenderSettings s;
  try {
    s.read(r);
    FAIL() << "accepted a negative depth";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.pointer(), "/max_depth");
  }
}

TEST(ScnImporter, CommaQuirkReproducedAndReported) {
  const Scene s = load_scene(kScenes / "ray_cast_cornel.scn");
  const Material& red = s.materials[static_cast<std::size_t>(s.find_material("Red"))];
  EXPECT_FLOAT_EQ(static_cast<float>(red.diffuse[0]), 0.65f);
  EXPECT_FLOAT_EQ(static_cast<float>(red.diffuse[1]), 0.05f);
  EXPECT_EQ(red.diffuse[2], 0.0);  // "0.05, 0.05": the read after the comma fails → 0
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("comma"), std::string::npos);
  SceneLoadOptions fixed;
  fixed.nrenderer_comma_quirk = false;
  const Scene f = load_scene(kScenes / "ray_cast_cornel.scn", fixed);
  EXPECT_FLOAT_EQ(static_cast<float>(f.materials[static_cast<std::size_t>(f.find_material("Red"))].diffuse[2]), 0.05f);
  // Translation applied, Scale ignored, lights absolute.
  EXPECT_EQ(s.parallelograms.size(), 5u);
  EXPECT_DOUBLE_EQ(s.parallelograms[0].corner[2], 278.0 + 1028.0);
  EXPECT_DOUBLE_EQ(s.point_lights.at(0).position[1], 273.0);
  const Scene pt = load_scene(kScenes / "pt_glass.scn");
  EXPECT_EQ(pt.materials[static_cast<std::size_t>(pt.find_material("Glass"))].kind, MaterialKind::Dielectric);
  EXPECT_FLOAT_EQ(static_cast<float>(pt.materials[static_cast<std::size_t>(pt.find_material("Glass"))].ior), 1.5f);
}

TEST(ScnImporter, ErrorsNameFileAndLine) {
  try {
    parse_scn("Begin Material\nMaterial W 0\nEnd\nBegin Model\nModel M\nSphere S Missing\nP 0 0 0\nR 1\nEnd\n", "x.scn");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), "x.scn:6: Sphere \"S\": no material named \"Missing\"");
  }
}

// The .scn files (the course's own, as distributed) and their JSON transcriptions (effective
// values in double precision) render the same image.
TEST(ScnImporter, ScnAndJsonTranscriptionsAgree) {
  for (const char* base : {"ray_cast_cornel", "path_tracing_cornel", "pt_glass"}) {
    Scene a = load_scene(kScenes / (std::string(base) + ".scn"));
    Scene b = load_scene(kScenes / (std::string(base) + ".json"));
    a.prepare();
    b.prepare();
    RenderSettings s;
    s.integrator = std::string(base) == "ray_cast_cornel" ? IntegratorKind::RayCast : IntegratorKind::Path;
    s.filter = PixelFilter::Box;
    s.width = s.height = 24;
    s.spp = 2;
    const RenderOutput ra = render(a, s, 3), rb = render(b, s, 3);
    double worst = 0;
    for (std::size_t i = 0; i < ra.mean.size(); ++i)
      worst = std::max(worst, std::abs(double(ra.mean.data()[i]) - double(rb.mean.data()[i])));
    EXPECT_LT(worst, 1e-4) << base;
  }
}

}  // namespace
}  // namespace lumiflow::render
