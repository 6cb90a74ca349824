#include <cmath>
#include <fstream>
#include <sstream>

#include "render/scene/scene_io.h"

namespace lumiflow::render {

void read_camera(ParamReader r, CameraDesc& c) {
  r.get("position", c.position).get("look_at", c.look_at).get("up", c.up).get("fov_deg", c.fov_deg);
  r.get("width", c.width).get("height", c.height);
  r.check("fov_deg", c.fov_deg > 0 && c.fov_deg < 180, "a vertical field of view in (0, 180) degrees");
  r.check("width", c.width > 0, "a positive pixel count");
  r.check("height", c.height > 0, "a positive pixel count");
  r.check("look_at", length_squared(c.look_at - c.position) > 0, "a point other than the camera position");
  r.check("up", length_squared(cross(c.up, c.position - c.look_at)) > 0, "an up vector not parallel to the view direction");
  r.finish();
}

namespace {

Material read_material_fields(ParamReader r) {
  Material m;
  r.require("name", m.name);
  if (!r.has("type")) throw ParamError(r.pointer_of("type"), "required key is missing");
  r.get_enum("type", m.kind,
             {{"lambertian", MaterialKind::Lambertian}, {"phong", MaterialKind::Phong},
              {"blinn_phong", MaterialKind::BlinnPhong}, {"dielectric", MaterialKind::Dielectric},
              {"conductor", MaterialKind::Conductor}});
  r.get("diffuse", m.diffuse).get("emission", m.emission);
  const bool phong = m.kind == MaterialKind::Phong || m.kind == MaterialKind::BlinnPhong;
  if (phong) r.get("specular", m.specular).get("exponent", m.exponent);
  if (m.kind == MaterialKind::Dielectric) r.get("ior", m.ior).get("absorption", m.absorption).get("tint", m.tint);
  if (m.kind == MaterialKind::Conductor) r.get("reflect", m.reflect);
  r.check("diffuse", min(m.diffuse, Vec3(0.0)) == Vec3(0.0), "non-negative colour components");
  r.check("emission", min(m.emission, Vec3(0.0)) == Vec3(0.0), "non-negative radiance components");
  r.check("exponent", m.exponent >= 0, "a non-negative Phong exponent");
  r.check("ior", m.ior > 0, "an index of refraction > 0");
  r.check("absorption", min(m.absorption, Vec3(0.0)) == Vec3(0.0), "non-negative absorption coefficients");
  r.finish();
  return m;
}

int material_of(ParamReader& r, const Scene& s) {
  std::string name;
  r.require("material", name);
  const int id = s.find_material(name);
  if (id < 0) {
    std::string known;
    for (const auto& m : s.materials) known += (known.empty() ? "" : ", ") + m.name;
    throw ParamError(r.pointer_of("material"), "no material named \"" + name + "\" (defined: " + known + ")");
  }
  return id;
}

void read_object(ParamReader r, Scene& s, const Vec3& translation) {
  std::string type;
  r.require("type", type);
  Vec3 t = translation, extra{0.0, 0.0, 0.0};
  r.get("translate", extra);
  t += extra;
  const int mat = material_of(r, s);
  if (type == "sphere") {
    Sphere sp;
    r.require("center", sp.centre).require("radius", sp.radius);
    r.check("radius", sp.radius > 0, "a positive radius");
    sp.centre += t;
    s.add_sphere(sp, mat);
  } else if (type == "triangle") {
    std::vector<Vec3> v;
    r.require("vertices", v);
    r.check("vertices", v.size() == 3, "three vertices");
    const Vec3 n = cross(v[1] - v[0], v[2] - v[0]);
    r.check("vertices", length(n) > 1e-12 * (length_squared(v[1] - v[0]) + length_squared(v[2] - v[0])),
            "a non-degenerate triangle (the three vertices are collinear)");
    Triangle tri = Triangle::from_vertices(v[0] + t, v[1] + t, v[2] + t);
    if (r.has("normal")) {
      Vec3 fn;
      r.get("normal", fn);
      r.check("normal", length(fn) > 0, "a non-zero normal");
      tri.normal = normalize(fn);
    }
    s.add_triangle(tri, mat);
  } else if (type == "parallelogram") {
    Vec3 corner, u, v;
    r.require("corner", corner).require("u", u).require("v", v);
    const Vec3 n = cross(u, v);
    r.check("v", length(n) > 1e-12 * (length_squared(u) + length_squared(v)),
            "an edge not parallel to u (degenerate parallelogram)");
    Vec3 fn = n;
    if (r.has("normal")) {
      r.get("normal", fn);
      r.check("normal", length(fn) > 0, "a non-zero normal");
    }
    s.add_parallelogram(Parallelogram::make(corner + t, u, v, fn), mat);
  } else if (type == "mesh") {
    std::filesystem::path file;
    double scale = 1.0;
    r.require_path("file", file).get("scale", scale);
    r.check("scale", scale > 0, "a positive scale");
    for (const Triangle& tri : load_obj(file, scale, t)) s.add_triangle(tri, mat);
  } else {
    throw ParamError(r.pointer_of("type"), "expected one of \"sphere\", \"triangle\", \"parallelogram\", \"mesh\", got \"" + type + "\"");
  }
  r.finish();
}

void read_light(ParamReader r, Scene& s) {
  std::string type;
  r.require("type", type);
  if (type == "point") {
    PointLight l;
    r.require("intensity", l.intensity).require("position", l.position);
    s.point_lights.push_back(l);
  } else if (type == "area") {
    AreaLight l;
    Vec3 corner, u, v;
    r.require("radiance", l.radiance).require("corner", corner).require("u", u).require("v", v);
    r.check("v", length(cross(u, v)) > 0, "an edge not parallel to u (degenerate area light)");
    l.shape = Parallelogram::make(corner, u, v, cross(u, v));
    s.area_lights.push_back(l);
  } else if (type == "directional") {
    DirectionalLight l;
    r.require("irradiance", l.irradiance).require("direction", l.direction);
    r.check("direction", length(l.direction) > 0, "a non-zero direction");
    l.direction = normalize(l.direction);
    s.directional_lights.push_back(l);
  } else {
    throw ParamError(r.pointer_of("type"), "expected one of \"point\", \"area\", \"directional\", got \"" + type + "\"");
  }
  r.finish();
}

}  // namespace

Scene parse_scene_json(const Json& json, const std::filesystem::path& base_dir, const std::string& file_label) {
  try {
    if (!json.is_object()) throw ParamError("", "a scene is a JSON object");
    ParamReader r(json, "", base_dir);
    Scene s;
    std::string schema, description;
    r.get("$schema", schema).get("description", description);
    if (r.has("camera")) read_camera(r.child("camera"), s.camera);
    for (ParamReader& m : r.children("materials")) {
      Material mat = read_material_fields(m);
      if (s.find_material(mat.name) >= 0)
        throw ParamError(m.pointer_of("name"), "material \"" + mat.name + "\" is defined twice");
      s.add_material(std::move(mat));
    }
    for (ParamReader& o : r.children("objects")) read_object(o, s, Vec3(0.0));
    for (ParamReader& m : r.children("models")) {
      std::string name;
      Vec3 translation{0.0, 0.0, 0.0};
      m.get("name", name).get("translation", translation);
      for (ParamReader& o : m.children("objects")) read_object(o, s, translation);
      m.finish();
    }
    for (ParamReader& l : r.children("lights")) read_light(l, s);
    r.finish();
    if (s.primitives.empty()) throw ParamError("/objects", "the scene has no objects");
    return s;
  } catch (const ParamError& e) {
    throw SceneError(file_label + ": " + (e.pointer().empty() ? "/" : e.pointer()) + ": " + e.message());
  } catch (const Json::exception& e) {
    throw SceneError(file_label + ": " + e.what());
  }
}

Scene load_scene(const std::filesystem::path& file, const SceneLoadOptions& options) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError(file.string() + ": cannot open the scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string ext = file.extension().string();
  if (ext == ".scn") return parse_scn(ss.str(), file.string(), options);
  if (ext != ".json") throw SceneError(file.string() + ": unknown scene format (expected .json or .scn)");
  Json j;
  try {
    j = Json::parse(ss.str());
  } catch (const Json::parse_error& e) {
    throw SceneError(file.string() + ": invalid JSON: " + e.what());
  }
  return parse_scene_json(j, file.parent_path(), file.string());
}

std::vector<Triangle> load_obj(const std::filesystem::path& file, double scale, const Vec3& translate) {
  std::ifstream in(file);
  if (!in) throw SceneError(file.string() + ": cannot open the OBJ file");
  std::vector<Vec3> v;
  std::vector<Triangle> out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      Vec3 p;
      ls >> p[0] >> p[1] >> p[2];
      if (!ls) throw SceneError(file.string() + ":" + std::to_string(line_no) + ": malformed vertex");
      v.push_back(scale * p + translate);
    } else if (tag == "f") {
      std::vector<int> idx;
      std::string tok;
      while (ls >> tok) {
        int i = std::stoi(tok.substr(0, tok.find('/')));
        if (i < 0) i = static_cast<int>(v.size()) + i + 1;  // relative index
        if (i < 1 || i > static_cast<int>(v.size()))
          throw SceneError(file.string() + ":" + std::to_string(line_no) + ": face index out of range");
        idx.push_back(i - 1);
      }
      for (std::size_t k = 2; k < idx.size(); ++k) {
        const Vec3& a = v[static_cast<std::size_t>(idx[0])];
        const Vec3& b = v[static_cast<std::size_t>(idx[k - 1])];
        const Vec3& c = v[static_cast<std::size_t>(idx[k])];
        if (length_squared(cross(b - a, c - a)) == 0.0)
          throw SceneError(file.string() + ":" + std::to_string(line_no) + ": degenerate triangle");
        out.push_back(Triangle::from_vertices(a, b, c));
      }
    }
  }
  return out;
}

}  // namespace lumiflow::render
