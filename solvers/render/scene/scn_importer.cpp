// NRenderer .scn importer (framework-facts §1.1): Begin Material/Model/Light … End blocks,
// one record per line; Scale is parsed and ignored and lights are not translated, as in
// NRenderer.
#include <algorithm>
#include <map>
#include <sstream>

#include "render/scene/scene_io.h"

namespace lumiflow::render {
namespace {

class ScnReader {
 public:
  ScnReader(std::string label, const SceneLoadOptions& o) : label_(std::move(label)), opt_(o) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw SceneError(label_ + ":" + std::to_string(line_no_) + ": " + what);
  }

  // Reads n floats the way NRenderer does: `stream >> float`; a failed read gives 0 and
  // leaves the stream failed, so the rest of the line is 0 as well.
  Vec3 floats3(std::istringstream& ls) {
    Vec3 v;
    for (int i = 0; i < 3; ++i) {
      float x = 0.0f;
      ls >> x;
      if (ls.fail()) x = 0.0f;
      v[i] = x;
    }
    return v;
  }
  double float1(std::istringstream& ls) {
    float x = 0.0f;
    ls >> x;
    if (ls.fail()) x = 0.0f;
    return x;
  }

  Scene parse(const std::string& text) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      ++line_no_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const auto first = line.find_first_not_of(" \t");
      if (first == std::string::npos || line[first] == '#') continue;
      if (line.find(',') != std::string::npos) {
        if (opt_.nrenderer_comma_quirk)
          scene_.warnings.push_back(label_ + ":" + std::to_string(line_no_) + ": comma in \"" + line +
                                    "\": read as NRenderer does (the value after the comma becomes 0)");
        else {
          scene_.warnings.push_back(label_ + ":" + std::to_string(line_no_) + ": comma in \"" + line +
                                    "\": treated as a separator (NRenderer would read 0 after it)");
          std::replace(line.begin(), line.end(), ',', ' ');
        }
      }
      std::istringstream ls(line);
      std::string key;
      ls >> key;
      record(key, ls);
    }
    if (!block_.empty()) fail("missing End of block " + block_);
    if (scene_.primitives.empty()) fail("the scene has no objects");
    return std::move(scene_);
  }

 private:
  struct Pending {
    std::string kind;  // Sphere, Triangle, Plane, Point, Area, Directional, Spot
    std::string name, material;
    std::map<std::string, Vec3> vec;
    std::map<std::string, double> num;
    int line = 0;
  };

  void record(const std::string& key, std::istringstream& ls) {
    if (key == "Begin") {
      flush();
      ls >> block_;
      if (block_ != "Material" && block_ != "Model" && block_ != "Light") fail("unknown block \"" + block_ + "\"");
      return;
    }
    if (key == "End") {
      flush();
      block_.clear();
      return;
    }
    if (block_.empty()) fail("\"" + key + "\" outside a Begin/End block");
    if (block_ == "Material") return material_record(key, ls);
    if (block_ == "Model" && key == "Model") {
      flush();
      translation_ = Vec3(0.0);
      return;
    }
    if (block_ == "Model" && key == "Translation") { translation_ = floats3(ls); return; }
    if (block_ == "Model" && key == "Scale") { floats3(ls); return; }  // parsed, ignored (NRenderer)
    static const char* shapes[] = {"Sphere", "Triangle", "Plane", "Point", "Area", "Directional", "Spot"};
    for (const char* s : shapes) {
      if (key == s) {
        flush();
        pending_.kind = key;
        pending_.line = line_no_;
        ls >> pending_.name >> pending_.material;
        return;
      }
    }
    if (pending_.kind.empty()) fail("\"" + key + "\" before any object or light");
    if (key == "R" || key == "HotSpot" || key == "Fallout") pending_.num[key] = float1(ls);
    else pending_.vec[key] = floats3(ls);
  }

  void material_record(const std::string& key, std::istringstream& ls) {
    if (key == "Material") {
      Material m;
      unsigned type = 0;
      ls >> m.name;
      ls >> type;
      if (m.name.empty()) fail("material without a name");
      static const MaterialKind kinds[] = {MaterialKind::Lambertian, MaterialKind::Phong, MaterialKind::Dielectric,
                                           MaterialKind::Conductor, MaterialKind::Phong};
      if (type > 4) fail("material type " + std::to_string(type) + " (custom) is not supported");
      if (type == 4) scene_.warnings.push_back(label_ + ":" + std::to_string(line_no_) + ": Plastic read as Phong");
      m.kind = kinds[type];
      if (m.kind == MaterialKind::Dielectric) m.ior = 1.0;  // NRenderer's template default
      if (scene_.find_material(m.name) >= 0) fail("material \"" + m.name + "\" defined twice");
      scene_.add_material(m);
      return;
    }
    if (key != "Prop") fail("unknown material record \"" + key + "\"");
    if (scene_.materials.empty()) fail("Prop before any Material");
    Material& m = scene_.materials.back();
    std::string prop, type;
    ls >> prop >> type;
    const bool is_vec = type == "RGB" || type == "Vec3" || type == "RGBA" || type == "Vec4";
    const Vec3 v = is_vec ? floats3(ls) : Vec3(0.0);
    const double x = is_vec ? 0.0 : float1(ls);
    if (prop == "diffuseColor") m.diffuse = v;
    else if (prop == "specularColor") m.specular = v;
    else if (prop == "specularEx") m.exponent = x;
    else if (prop == "ior" || prop == "refractIndex") m.ior = x;
    else if (prop == "absorbed") m.tint = v;
    else if (prop == "reflect") m.reflect = v;
    else if (prop == "diffuseMap") scene_.warnings.push_back(label_ + ":" + std::to_string(line_no_) + ": textures ignored");
    else fail("unknown material property \"" + prop + "\"");
    if (m.kind == MaterialKind::Dielectric && !(m.ior > 0)) fail("ior must be > 0");
  }

  Vec3 need(const char* key) {
    auto it = pending_.vec.find(key);
    if (it == pending_.vec.end()) {
      line_no_ = pending_.line;
      fail(pending_.kind + " \"" + pending_.name + "\" has no " + key);
    }
    return it->second;
  }

  int material() {
    const int id = scene_.find_material(pending_.material);
    if (id < 0) {
      line_no_ = pending_.line;
      fail(pending_.kind + " \"" + pending_.name + "\": no material named \"" + pending_.material + "\"");
    }
    return id;
  }

  void flush() {
    if (pending_.kind.empty()) return;
    const int saved = line_no_;
    const std::string& k = pending_.kind;
    if (k == "Sphere") {
      auto it = pending_.num.find("R");
      if (it == pending_.num.end() || !(it->second > 0)) { line_no_ = pending_.line; fail("sphere \"" + pending_.name + "\" needs R > 0"); }
      scene_.add_sphere({need("P") + translation_, it->second}, material());
    } else if (k == "Triangle") {
      const Vec3 a = need("V1") + translation_, b = need("V2") + translation_, c = need("V3") + translation_;
      if (length_squared(cross(b - a, c - a)) == 0.0) { line_no_ = pending_.line; fail("degenerate triangle \"" + pending_.name + "\""); }
      Triangle t = Triangle::from_vertices(a, b, c);
      if (pending_.vec.count("N") && length(pending_.vec["N"]) > 0) t.normal = normalize(pending_.vec["N"]);
      scene_.add_triangle(t, material());
    } else if (k == "Plane") {
      const Vec3 u = need("U"), v = need("V");
      if (length_squared(cross(u, v)) == 0.0) { line_no_ = pending_.line; fail("degenerate plane \"" + pending_.name + "\""); }
      Vec3 n = pending_.vec.count("N") ? pending_.vec["N"] : cross(u, v);
      if (length(n) == 0.0) n = cross(u, v);
      scene_.add_parallelogram(Parallelogram::make(need("P") + translation_, u, v, n), material());
    } else if (k == "Point") {
      scene_.point_lights.push_back({need("IRV"), need("P")});
    } else if (k == "Area") {
      const Vec3 u = need("U"), v = need("V");
      scene_.area_lights.push_back({need("IRV"), Parallelogram::make(need("P"), u, v, cross(u, v))});
    } else if (k == "Directional") {
      scene_.directional_lights.push_back({need("IRV"), normalize(need("D"))});
    } else if (k == "Spot") {
      scene_.warnings.push_back(label_ + ":" + std::to_string(pending_.line) + ": spot light ignored");
    }
    line_no_ = saved;
    pending_ = Pending{};
  }

  std::string label_;
  SceneLoadOptions opt_;
  Scene scene_;
  std::string block_;
  Vec3 translation_{0.0, 0.0, 0.0};
  Pending pending_;
  int line_no_ = 0;
};

}  // namespace

Scene parse_scn(const std::string& text, const std::string& file_label, const SceneLoadOptions& options) {
  return ScnReader(file_label, options).parse(text);
}

}  // namespace lumiflow::render
