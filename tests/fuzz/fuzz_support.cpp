#include "fuzz_support.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cxxabi.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <new>
#include <set>
#include <sstream>
#include <stdexcept>
#include <typeinfo>

#include "harness/spec.h"
#include "render/scene/scene_io.h"

#if defined(__SANITIZE_ADDRESS__)
#define LUMIFLOW_FUZZ_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LUMIFLOW_FUZZ_ASAN 1
#endif
#endif

namespace lumiflow::fuzz {

// ---------------------------------------------------------------------------------------------
// Small helpers

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

std::vector<fs::path> sorted_files(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<std::string> split(const std::string& s, const std::string& sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = s.find(sep, start);
    if (at == std::string::npos) {
      out.push_back(s.substr(start));
      return out;
    }
    out.push_back(s.substr(start, at - start));
    start = at + sep.size();
  }
}

void collect_strings(const Json& j, std::vector<std::string>& out) {
  if (j.is_string()) out.push_back(j.get<std::string>());
  else if (j.is_array() || j.is_object())
    for (const auto& v : j) collect_strings(v, out);
}

}  // namespace

std::string target_name(Target t) {
  switch (t) {
    case Target::Spec: return "spec";
    case Target::RenderScene: return "render_scene";
    case Target::Scn: return "scn";
    case Target::Obj: return "obj";
    case Target::EulerScene: return "euler_scene";
    case Target::SphScene: return "sph_scene";
    case Target::RenderSpecScene: return "render_spec_scene";
  }
  return "?";
}

std::optional<Target> target_from_name(const std::string& name) {
  for (Target t : kAllTargets)
    if (target_name(t) == name) return t;
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Workspace

Workspace::Workspace(const fs::path& source_dir) : source_(source_dir) {
  const char* tmp = std::getenv("TMPDIR");
  std::string templ = (fs::path(tmp && *tmp ? tmp : "/tmp") / "lumiflow-fuzz-XXXXXX").string();
  if (!mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed: " + std::string(std::strerror(errno)));
  root_ = templ;
  fs::copy(source_ / "experiments", experiments(), fs::copy_options::recursive);
  // The fuzz corpus lives beside the render scenes, so scenes can reference the meshes.
  const fs::path render = experiments() / "scenes" / "render";
  for (const auto& p : sorted_files(source_ / "tests" / "fuzz" / "corpus" / "obj", ".obj"))
    fs::copy_file(p, render / p.filename(), fs::copy_options::overwrite_existing);
  for (const auto& p : sorted_files(source_ / "tests" / "fuzz" / "corpus" / "render", ".json"))
    fs::copy_file(p, render / p.filename(), fs::copy_options::overwrite_existing);
  // A FIFO with no writer: opening it for reading blocks forever (hostile "scene" path).
  mkfifo((render / "fuzz.fifo").c_str(), 0600);
}

Workspace::~Workspace() {
  if (std::getenv("LUMIFLOW_FUZZ_KEEP")) return;
  std::error_code ec;
  fs::remove_all(root_, ec);
}

std::vector<Seed> Workspace::seeds(Target t) const {
  std::vector<Seed> out;
  const fs::path ex = experiments();
  switch (t) {
    case Target::Spec:
      for (const char* family : {"euler", "render", "sph"})
        for (const auto& p : sorted_files(ex / family, ".json")) {
          Seed s;
          s.target = t;
          s.label = std::string(family) + "/" + p.filename().string();
          s.text = slurp(p);
          s.ext = ".json";
          s.spec_family = family;
          s.spec_stem = p.stem().string();
          out.push_back(std::move(s));
        }
      break;
    case Target::RenderScene:
    case Target::Scn:
    case Target::Obj: {
      const std::string ext = t == Target::RenderScene ? ".json" : t == Target::Scn ? ".scn" : ".obj";
      std::vector<fs::path> files;
      if (t == Target::Obj) {
        // Every .obj under experiments/scenes (the copied corpus included).
        for (const auto& e : fs::recursive_directory_iterator(ex / "scenes"))
          if (e.is_regular_file() && e.path().extension() == ".obj") files.push_back(e.path());
        std::sort(files.begin(), files.end());
      } else {
        files = sorted_files(ex / "scenes" / "render", ext);
      }
      for (const auto& p : files) {
        if (ends_with(p.filename().string(), ".schema.json")) continue;
        Seed s;
        s.target = t;
        s.file_rel = fs::relative(p, ex).generic_string();
        s.label = s.file_rel;
        s.text = slurp(p);
        s.ext = ext;
        out.push_back(std::move(s));
      }
      break;
    }
    case Target::EulerScene:
    case Target::SphScene:
    case Target::RenderSpecScene: {
      // (spec, scene) pairs: every scene file of the family that a spec refers to.
      const std::string family = t == Target::EulerScene ? "euler" : t == Target::SphScene ? "sph" : "render";
      for (const char* spec_family : {"euler", "render", "sph"})
        for (const auto& p : sorted_files(ex / spec_family, ".json")) {
          Json spec;
          try {
            spec = Json::parse(slurp(p));
          } catch (const std::exception&) {
            continue;
          }
          std::vector<std::string> strings;
          collect_strings(spec, strings);
          std::set<std::string> seen;
          for (const auto& str : strings) {
            if (!ends_with(str, ".json") && !ends_with(str, ".scn")) continue;
            const fs::path scene = (p.parent_path() / str).lexically_normal();
            std::error_code ec;
            if (!fs::is_regular_file(scene, ec)) continue;
            const std::string rel = fs::relative(scene, ex).generic_string();
            if (rel.rfind("scenes/" + family + "/", 0) != 0 || !seen.insert(rel).second) continue;
            Seed s;
            s.target = t;
            s.spec_family = spec_family;
            s.spec_stem = p.stem().string();
            s.file_rel = rel;
            s.label = std::string(spec_family) + "/" + p.filename().string() + " -> " + rel;
            s.text = slurp(scene);
            s.ext = scene.extension().string();
            out.push_back(std::move(s));
          }
        }
      break;
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Mutations

namespace {

class Draw {
 public:
  explicit Draw(Rng& rng) : rng_(rng) {}
  std::uint32_t below(std::uint32_t n) { return n == 0 ? 0 : rng_.next_u32() % n; }
  bool one_in(std::uint32_t n) { return below(n) == 0; }
  template <class C>
  const auto& pick(const C& c) {
    return c[below(static_cast<std::uint32_t>(std::size(c)))];
  }

 private:
  Rng& rng_;
};

// Numbers as text, so that values JSON libraries cannot hold (1e999) reach the parser.
const std::vector<std::string> kExtremeNumbers = {
    "0",    "-1",   "1",           "1e308",      "-1e308",     "1e-320",     "4294967328",          "4294967296",
    "4294967295",   "2147483648",  "-2147483649", "2147483647", "9223372036854775807", "9223372036854775808",
    "18446744073709551615",        "18446744073709551616",     "1e999",      "-1e999",  "-0",  "-0.0",
    "0.5",  "1e19", "-1e19",       "123456789012345678901234567890",         "65536",  "1e9",  "1e12", "100000000",
    "3.0",  "1e-300", "2.5e-308",  "0.1",        "-2",         "7",          "1e6",       "16777217"};

// Tokens for the text formats (and for JSON at the byte level).
const std::vector<std::string> kNumberTokens = {
    "nan",  "NaN",  "inf", "-inf",  "Infinity", "1e308", "-1e308", "1e999", "-1e999", "1e39", "-1e39", "3.5e38",
    "abc",  "0x10", "4294967328",   "2147483647", "2147483648", "-2147483648", "-2147483649", "99999999999999999999",
    "-1",   "0",    "-0", "1e-320", "1e-45",  ".",    "-",     "+",      "e",     "1e",    "1.2.3",  "00001",
    "1/2/3", "-1/-1/-1", "//", "1//", "/1", "0/0", "1/", "65535", "4294967295", "18446744073709551616"};

const std::vector<std::string> kScnKeywords = {
    "Begin",  "End",      "Material", "Model",     "Light",   "Prop",        "diffuseColor", "specularColor",
    "specularEx", "ior",  "refractIndex", "absorbed", "reflect", "diffuseMap", "RGB",       "RGBA",
    "Vec3",   "Vec4",     "Float",    "Sphere",    "Triangle", "Plane",      "Point",        "Area",
    "Directional", "Spot", "Translation", "Scale", "R",         "P",          "N",            "U",
    "V",      "V1",       "V2",       "V3",        "IRV",      "D",          "HotSpot",      "Fallout",
    "White",  "Red",      "#"};

const std::vector<std::string> kScnLines = {
    "Begin Material", "Begin Model", "Begin Light", "Begin Camera", "End", "Material X 0", "Material X 5",
    "Material X 4294967295", "Material X -1", "Material X 2", "Material", "Prop ior Float 0",
    "Prop ior Float nan", "Prop diffuseColor RGB nan nan nan", "Prop diffuseColor RGB 1e39 1e39 1e39",
    "Prop specularEx Float -1e38", "Prop", "Prop diffuseMap Texture x.png", "Sphere S White", "R 1e39", "R -1",
    "R nan", "R 0", "P 1e38 1e38 1e38", "P 3e38 -3e38 3e38", "Translation 3e38 3e38 3e38", "Scale 0 0 0",
    "Triangle T White", "V1 0 0 0", "V2 0 0 0", "V3 1 1 1", "Plane Q White", "U 0 0 0", "V 0 0 0",
    "N 0 0 0", "Point L", "Area A", "Directional D", "D 0 0 0", "IRV 1e38 1e38 1e38", "IRV nan 0 0",
    "Spot S", "HotSpot 1e39", "Model M", "Model", "Sphere", "Sphere S NoSuchMaterial", "\t", "\r"};

const std::vector<std::string> kObjLines = {
    "v 0 0 0", "v nan nan nan", "v inf 0 0", "v 1e308 1e308 1e308", "v -1e308 0 1e308", "v 1 2", "v",
    "v 1e999 0 0", "f 1 2 3", "f -1 -2 -3", "f 0 1 2", "f 1 1 1", "f 2147483647 1 2", "f -2147483648 1 2",
    "f -2147483647 1 2", "f 99999999999 1 2", "f 4294967328 1 2", "f 1/1/1 2/2/2 3/3/3", "f 1//1 2//2 3//3",
    "f -1", "f", "f abc 1 2", "f 0x10 1 2", "f 1e3 1 2", "f 1 2 3 4 5 6 7 8", "f /1 /2 /3", "vn 0 0 1",
    "vt 0 0", "vp 1 2 3", "o x", "g x", "usemtl x", "mtllib x.mtl", "s off", "l 1 2", "#", "\r", "\t",
    "v 3e38 3e38 3e38 1", "f 1 2 3 # comment"};

const std::vector<std::string> kJsonTokens = {"{", "}", "[", "]", ",", ":", "\"", "\\", "null", "true", "1e999",
                                             "\\u0000", "\\ud800", "/*", "//", "\x00", "\xff", "\xc3\x28"};

// Strings that are paths, wrong enum values or encodings a user (or an attacker) could write.
std::vector<std::string> string_variants(const std::string& original) {
  std::string upper = original;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  std::string no_ext = fs::path(original).replace_extension().string();
  return {"", " ", ".", "..", "/", "/dev/zero", "/dev/null", "/dev/urandom", "/proc/self/status", "/etc/passwd",
          "/nonexistent/x.json", "missing.json", "../scenes", "../scenes/render/fuzz.fifo", "fuzz.fifo",
          "../render/fuzz.fifo", "../scenes/render/ray_cast_cornel.scn", "../scenes/render/fuzz_cube.obj",
          "../scenes/euler/cube3d.json", "../scenes/sph/block2d_seed.json", "../scenes/render/scene.schema.json",
          "../render/whitted_cornell.json", "../../render/whitted_cornell.json", "fuzz_cube.obj",
          "ray_cast_cornel.scn", "whitted_cornell.json", "nan", "inf", "-inf", "1e999", "NaN", "true", "0x10",
          "\u00e9\u00e8\u4e2d", std::string("a\0b", 3), "a\nb", "\\", "C:\\scene.json", "~/x", "${HOME}",
          "%s%s%s%n", original + "x", upper, original + ".scn", original + ".obj", no_ext, original + "/",
          original + original};
}

std::string long_string(Draw& d) {
  switch (d.below(5)) {
    case 0: return std::string(30000, 'a');
    case 1: {
      std::string s;
      while (s.size() < 30000) s += "../";
      return s;
    }
    case 2: {
      std::string s;
      while (s.size() < 30000) s += "a/";
      return s + "x.json";
    }
    case 3: return std::string(30000, 'x') + ".json";
    default: {
      std::string s;
      while (s.size() < 30000) s += "\u00e9";
      return s;
    }
  }
}

Json small_value(Draw& d) {
  switch (d.below(16)) {
    case 0: return "abc";
    case 1: return true;
    case 2: return false;
    case 3: return nullptr;
    case 4: return Json::array();
    case 5: return Json::object();
    case 6: return Json::array({1, 2, 3});
    case 7: return Json{{"fuzz", 1}};
    case 8: return 0;
    case 9: return 1.5;
    case 10: return -7;
    case 11: return Json::array({Json::array()});
    case 12: return Json::array({nullptr});
    case 13: return Json::array({"a", "b"});
    case 14: return Json::array({1.0, 2.0});
    default: return "1";
  }
}

class JsonMutator {
 public:
  JsonMutator(Draw& d) : d_(d) {}

  std::string run(const std::string& seed_text) {
    Json doc = Json::parse(seed_text);
    const int n = d_.one_in(2) ? 1 : 2 + static_cast<int>(d_.below(2));
    for (int i = 0; i < n; ++i) once(doc);
    std::string text = doc.dump(d_.one_in(2) ? -1 : 1, ' ', false, Json::error_handler_t::replace);
    // Substitute the raw-text placeholders, last first (a later one may contain earlier ones).
    for (std::size_t k = raws_.size(); k-- > 0;) {
      const std::string ph = Json(placeholder_text(k)).dump();
      for (std::size_t at = text.find(ph); at != std::string::npos; at = text.find(ph, at + raws_[k].size()))
        text.replace(at, ph.size(), raws_[k]);
    }
    return text;
  }

 private:
  static std::string placeholder_text(std::size_t k) { return "\x01R" + std::to_string(k) + "\x01"; }
  Json raw(std::string text) {
    raws_.push_back(std::move(text));
    return Json(placeholder_text(raws_.size() - 1));
  }

  // All node pointers of the document (seeds are small).
  static void walk(const Json& j, const Json::json_pointer& here, std::vector<Json::json_pointer>& out) {
    out.push_back(here);
    if (j.is_object())
      for (auto it = j.begin(); it != j.end(); ++it) walk(*it, here / it.key(), out);
    else if (j.is_array())
      for (std::size_t i = 0; i < j.size(); ++i) walk(j[i], here / i, out);
  }

  Json::json_pointer pick_node(Json& doc, const std::function<bool(const Json&)>& want, bool allow_root = true) {
    std::vector<Json::json_pointer> all, good;
    walk(doc, Json::json_pointer(), all);
    for (const auto& p : all)
      if ((allow_root || !p.empty()) && want(doc.at(p))) good.push_back(p);
    if (good.empty()) return all[d_.below(static_cast<std::uint32_t>(all.size()))];
    return good[d_.below(static_cast<std::uint32_t>(good.size()))];
  }

  void once(Json& doc) {
    const auto any = [](const Json&) { return true; };
    const auto number = [](const Json& j) { return j.is_number(); };
    const auto string = [](const Json& j) { return j.is_string(); };
    const auto array = [](const Json& j) { return j.is_array() && !j.empty(); };
    const auto object = [](const Json& j) { return j.is_object(); };
    static const int weights[] = {6, 2, 3, 1, 4, 1, 3, 2, 2, 1, 2, 2, 1};
    int total = 0;
    for (int w : weights) total += w;
    int r = static_cast<int>(d_.below(static_cast<std::uint32_t>(total))), op = 0;
    while (r >= weights[op]) r -= weights[op++];

    switch (op) {
      case 0: {  // an extreme number, as text
        doc[pick_node(doc, number)] = raw(d_.pick(kExtremeNumbers));
        break;
      }
      case 1: {  // a number nudged
        const auto p = pick_node(doc, number);
        Json& n = doc[p];
        const double x = n.is_number() ? n.get<double>() : 1.0;
        switch (d_.below(7)) {
          case 0: n = -x; break;
          case 1: n = x + 1; break;
          case 2: n = x - 1; break;
          case 3: n = x * 1000; break;
          case 4: n = x * 1e6; break;
          case 5: n = x / 1000; break;
          default: n = raw(n.is_number_integer() ? n.dump() + ".0" : n.dump() + "e0"); break;
        }
        break;
      }
      case 2: doc[pick_node(doc, any)] = small_value(d_); break;  // a wrong type
      case 3: doc[pick_node(doc, string)] = long_string(d_); break;
      case 4: {  // hostile strings (paths, enum values, encodings)
        const auto p = pick_node(doc, string);
        Json& s = doc[p];
        const std::string original = s.is_string() ? s.get<std::string>() : "";
        if (d_.one_in(10)) s = raw("\"\xff\xfe\xc3\x28\"");  // invalid UTF-8
        else s = d_.pick(string_variants(original));
        break;
      }
      case 5: {  // an empty container
        const auto p = pick_node(doc, [](const Json& j) { return j.is_structured(); });
        doc[p] = doc[p].is_object() ? Json::object() : Json::array();
        break;
      }
      case 6: {  // a deleted key or item
        const auto p = pick_node(doc, any, false);
        if (p.empty()) break;
        Json& parent = doc[p.parent_pointer()];
        const std::string last = p.back();
        if (parent.is_object()) parent.erase(last);
        else if (parent.is_array()) parent.erase(static_cast<std::size_t>(std::stoul(last)));
        break;
      }
      case 7: {  // an item duplicated many times (as text: cheap even 100,000 times)
        const auto p = pick_node(doc, array);
        Json& a = doc[p];
        if (!a.is_array() || a.empty()) break;
        static const std::size_t counts[] = {2, 3, 10, 100, 1000, 10000, 100000};
        const std::size_t which = d_.below(static_cast<std::uint32_t>(a.size()));
        const std::string item = a[which].dump(-1, ' ', false, Json::error_handler_t::replace);
        const std::size_t count = std::min<std::size_t>(d_.pick(counts), (std::size_t(2) << 20) / (item.size() + 1));
        std::string text = "[";
        for (std::size_t i = 0; i < a.size(); ++i) {
          text += (i ? "," : "") + a[i].dump(-1, ' ', false, Json::error_handler_t::replace);
          if (i == which)
            for (std::size_t k = 0; k < count; ++k) text += "," + item;
        }
        a = raw(text + "]");
        break;
      }
      case 8: {  // an array resized (vectors of the wrong dimension)
        const auto p = pick_node(doc, array);
        Json& a = doc[p];
        if (!a.is_array() || a.empty()) break;
        if (d_.one_in(2)) a.erase(a.size() - 1);
        else a.push_back(a.back());
        break;
      }
      case 9: {  // deep nesting around a value
        const auto p = pick_node(doc, any);
        static const std::size_t depths[] = {63, 64, 65, 200, 1000, 100000};
        const std::size_t depth = d_.pick(depths);
        const std::string inner = doc[p].dump(-1, ' ', false, Json::error_handler_t::replace);
        std::string text;
        if (d_.one_in(2)) {
          text.reserve(2 * depth + inner.size());
          text.append(depth, '[');
          text += inner;
          text.append(depth, ']');
        } else {
          for (std::size_t i = 0; i < depth; ++i) text += "{\"a\":";
          text += inner;
          text.append(depth, '}');
        }
        doc[p] = raw(std::move(text));
        break;
      }
      case 10: {  // an unknown key
        const auto p = pick_node(doc, object);
        Json& o = doc[p];
        if (!o.is_object()) break;
        static const std::vector<std::string> keys = {"fuzz_unknown", "", "$ref", "a.b", "/", "~1", "..",
                                                      "__proto__", "NaN", "params", "scene"};
        const std::string key = d_.one_in(8) ? std::string(30000, 'k') : d_.pick(keys);
        o[key] = small_value(d_);
        break;
      }
      case 11: {  // a node replaced by a copy of another
        const auto from = pick_node(doc, any);
        const Json copy = doc[from];
        doc[pick_node(doc, any)] = copy;
        break;
      }
      default: {  // a duplicated key (the parser keeps one of them)
        const auto p = pick_node(doc, [](const Json& j) { return j.is_object() && !j.empty(); });
        Json& o = doc[p];
        if (!o.is_object() || o.empty()) break;
        std::string text = "{";
        bool first = true;
        for (auto it = o.begin(); it != o.end(); ++it) {
          const std::string member = Json(it.key()).dump() + ":" + it->dump(-1, ' ', false, Json::error_handler_t::replace);
          text += (first ? "" : ",") + member + "," + Json(it.key()).dump() + ":" + small_value(d_).dump();
          first = false;
        }
        o = raw(text + "}");
        break;
      }
    }
  }

  Draw& d_;
  std::vector<std::string> raws_;
};

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string::npos) {
      lines.push_back(text.substr(start));
      break;
    }
    lines.push_back(text.substr(start, nl - start + 1));
    start = nl + 1;
  }
  return lines;
}

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l;
  return out;
}

// Spans of number-like tokens ([-+.0-9eE] runs with a digit) and of words.
std::vector<std::pair<std::size_t, std::size_t>> token_spans(const std::string& t, bool numbers) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  const auto numeric = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E'; };
  const auto wordy = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; };
  std::size_t i = 0;
  while (i < t.size()) {
    if (numbers ? numeric(t[i]) : wordy(t[i])) {
      std::size_t j = i;
      bool digit = false;
      while (j < t.size() && (numbers ? numeric(t[j]) : wordy(t[j]))) digit |= std::isdigit(static_cast<unsigned char>(t[j++])) != 0;
      if (!numbers || digit) out.push_back({i, j - i});
      i = j;
    } else {
      ++i;
    }
  }
  return out;
}

}  // namespace

std::string mutate_json(const std::string& seed_json, Rng& rng) {
  Draw d(rng);
  JsonMutator m(d);
  std::string text = m.run(seed_json);
  if (d.one_in(8)) text = mutate_bytes(text, rng, TextDialect::Json);
  return text;
}

std::string mutate_bytes(const std::string& input, Rng& rng, TextDialect dialect) {
  Draw d(rng);
  std::string t = input;
  const std::vector<std::string>& lines_dict = dialect == TextDialect::Obj ? kObjLines : kScnLines;
  const auto token = [&]() -> std::string {
    switch (dialect) {
      case TextDialect::Json: return d.one_in(2) ? d.pick(kJsonTokens) : d.pick(kNumberTokens);
      case TextDialect::Scn: return d.one_in(2) ? d.pick(kScnKeywords) : d.pick(kNumberTokens);
      case TextDialect::Obj: return d.pick(kNumberTokens);
    }
    return "";
  };
  const int n = 1 + static_cast<int>(d.below(4));
  for (int i = 0; i < n; ++i) {
    const std::size_t size = t.size();
    const std::size_t pos = size ? d.below(static_cast<std::uint32_t>(size)) : 0;
    switch (d.below(13)) {
      case 0:  // bit flip
        if (size) t[pos] = static_cast<char>(t[pos] ^ (1 << d.below(8)));
        break;
      case 1: {  // an interesting byte
        static const char bytes[] = {'\0', '\xff', '\n', ',', '-', '.', 'e', '/', '#', ' ', '\r', '"', '\\'};
        if (size) t[pos] = d.pick(bytes);
        break;
      }
      case 2:  // an inserted token
        t.insert(std::min(pos, t.size()), (d.one_in(2) ? " " : "") + token() + (d.one_in(2) ? " " : ""));
        break;
      case 3:  // a deleted range
        if (size) t.erase(pos, 1 + d.below(32));
        break;
      case 4:  // truncation
        t.resize(pos);
        break;
      case 5: {  // a line duplicated many times
        auto lines = split_lines(t);
        if (lines.empty()) break;
        static const std::size_t counts[] = {2, 10, 1000, 100000};
        const std::size_t which = d.below(static_cast<std::uint32_t>(lines.size()));
        std::string line = lines[which];
        if (line.empty() || line.back() != '\n') line += '\n';
        const std::size_t count = std::min<std::size_t>(d.pick(counts), (std::size_t(2) << 20) / line.size());
        std::string block;
        block.reserve(line.size() * count);
        for (std::size_t k = 0; k < count; ++k) block += line;
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(which), block);
        t = join(lines);
        break;
      }
      case 6: {  // a deleted line
        auto lines = split_lines(t);
        if (lines.empty()) break;
        lines.erase(lines.begin() + d.below(static_cast<std::uint32_t>(lines.size())));
        t = join(lines);
        break;
      }
      case 7: {  // an inserted record line
        auto lines = split_lines(t);
        const std::size_t at = d.below(static_cast<std::uint32_t>(lines.size() + 1));
        std::string line = dialect == TextDialect::Json ? token() : d.pick(lines_dict);
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(at), line + "\n");
        t = join(lines);
        break;
      }
      case 8: {  // a number replaced
        const auto spans = token_spans(t, true);
        if (spans.empty()) break;
        const auto [at, len] = spans[d.below(static_cast<std::uint32_t>(spans.size()))];
        t.replace(at, len, d.pick(kNumberTokens));
        break;
      }
      case 9: {  // a word replaced
        const auto spans = token_spans(t, false);
        if (spans.empty()) break;
        const auto [at, len] = spans[d.below(static_cast<std::uint32_t>(spans.size()))];
        t.replace(at, len, dialect == TextDialect::Obj ? std::string(d.one_in(2) ? "f" : "v") : token());
        break;
      }
      case 10: {  // two lines swapped
        auto lines = split_lines(t);
        if (lines.size() < 2) break;
        std::swap(lines[d.below(static_cast<std::uint32_t>(lines.size()))],
                  lines[d.below(static_cast<std::uint32_t>(lines.size()))]);
        t = join(lines);
        break;
      }
      case 11: {  // one very long line
        std::string line;
        if (dialect == TextDialect::Obj) {
          line = "f";
          for (int k = 0; k < 100000; ++k) line += " " + std::to_string(1 + k % 3);
        } else if (dialect == TextDialect::Scn) {
          line = d.one_in(2) ? "Material " + std::string(30000, 'M') + " 0" : "Sphere " + std::string(30000, 'S') + " White";
        } else {
          line = "\"" + std::string(30000, 'a') + "\"";
        }
        auto lines = split_lines(t);
        const std::size_t at = d.below(static_cast<std::uint32_t>(lines.size() + 1));
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(at), line + "\n");
        t = join(lines);
        break;
      }
      default: {  // a number token written over a random position
        const std::string tok = d.pick(kNumberTokens);
        if (size) t.replace(pos, std::min(tok.size(), size - pos), tok);
        break;
      }
    }
  }
  return t;
}

std::string make_mutant(Target target, const std::vector<Seed>& seeds, std::uint64_t seed, std::uint64_t index,
                        std::size_t& seed_index) {
  Rng rng(seed, {static_cast<std::uint64_t>(target) + 1, index});
  seed_index = seeds.empty() ? 0 : rng.next_u32() % seeds.size();
  if (seeds.empty()) return "";
  const Seed& s = seeds[seed_index];
  if (s.ext == ".json") {
    // Mostly structure-aware; one in ten a plain byte mutation (syntax errors, odd bytes).
    if (rng.next_u32() % 10 == 0) return mutate_bytes(s.text, rng, TextDialect::Json);
    try {
      return mutate_json(s.text, rng);
    } catch (const Json::exception&) {  // a seed that is not JSON (a regression file, a broken edit)
      return mutate_bytes(s.text, rng, TextDialect::Json);
    }
  }
  const TextDialect dialect = s.ext == ".obj" ? TextDialect::Obj : TextDialect::Scn;
  std::string text = mutate_bytes(s.text, rng, dialect);
  if (rng.next_u32() % 4 == 0) text = mutate_bytes(text, rng, dialect);
  return text;
}

// ---------------------------------------------------------------------------------------------
// The oracle

Limits Limits::from_env() {
  Limits l;
  if (const char* v = std::getenv("LUMIFLOW_FUZZ_TIMEOUT_S")) l.timeout_s = std::max(1, std::atoi(v));
  if (const char* v = std::getenv("LUMIFLOW_FUZZ_MEM_MB")) l.memory_mb = static_cast<std::size_t>(std::atoll(v));
  if (const char* v = std::getenv("LUMIFLOW_FUZZ_VERBOSE")) l.quiet = std::string(v).empty() || std::string(v) == "0";
  return l;
}

std::string kind_name(Outcome::Kind k) {
  switch (k) {
    case Outcome::Accepted: return "accepted";
    case Outcome::Rejected: return "rejected";
    case Outcome::Crash: return "crash";
    case Outcome::Hang: return "hang";
    case Outcome::BadAlloc: return "bad_alloc";
    case Outcome::NonStdException: return "non_std_exception";
    case Outcome::EmptyMessage: return "empty_message";
    case Outcome::NoFile: return "message_without_file";
  }
  return "?";
}

namespace {

void write_all(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n <= 0) {
      if (n < 0 && errno == EINTR) continue;
      return;
    }
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

Outcome run_isolated(const std::function<void()>& call, const std::vector<std::string>& names, const Limits& limits) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::close(fds[0]);
    if (limits.quiet) {
      const int dn = ::open("/dev/null", O_WRONLY);
      if (dn >= 0) {
        ::dup2(dn, 1);
        ::dup2(dn, 2);
      }
    }
#ifndef LUMIFLOW_FUZZ_ASAN
    if (limits.memory_mb > 0) {
      rlimit rl{};
      rl.rlim_cur = rl.rlim_max = static_cast<rlim_t>(limits.memory_mb) << 20;
      setrlimit(RLIMIT_AS, &rl);
    }
#endif
    signal(SIGALRM, SIG_DFL);
    alarm(static_cast<unsigned>(limits.timeout_s));
    char kind = Outcome::Accepted;
    std::string message;
    try {
      call();
    } catch (const std::bad_alloc& e) {
      kind = Outcome::BadAlloc;
      message = std::string("std::bad_alloc: ") + e.what();
    } catch (const std::exception& e) {
      message = e.what();
      bool named = names.empty();
      for (const auto& n : names) named = named || (!n.empty() && message.find(n) != std::string::npos);
      kind = message.empty() ? Outcome::EmptyMessage : named ? Outcome::Rejected : Outcome::NoFile;
      if (kind != Outcome::Rejected) {
        int status = 0;
        char* name = abi::__cxa_demangle(typeid(e).name(), nullptr, nullptr, &status);
        message = "[" + std::string(status == 0 && name ? name : typeid(e).name()) + "] " + message;
        std::free(name);
      }
    } catch (...) {
      kind = Outcome::NonStdException;
      message = "an exception not derived from std::exception";
    }
    alarm(0);
    if (message.size() > 4000) message = message.substr(0, 4000) + "...";
    write_all(fds[1], std::string(1, kind) + message);
    ::close(fds[1]);
    _exit(0);
  }
  ::close(fds[1]);
  std::string data;
  bool killed = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(limits.timeout_s + 5);
  char buf[8192];
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      ::kill(pid, SIGKILL);
      killed = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    data.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  Outcome o;
  if (killed || (WIFSIGNALED(status) && (WTERMSIG(status) == SIGALRM || WTERMSIG(status) == SIGXCPU))) {
    o.kind = Outcome::Hang;
    o.message = "no result after " + std::to_string(limits.timeout_s) + " s (watchdog)";
    return o;
  }
  if (WIFSIGNALED(status)) {
    o.kind = Outcome::Crash;
    o.message = "killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
    return o;
  }
  if (data.empty() || (WIFEXITED(status) && WEXITSTATUS(status) != 0)) {
    o.kind = Outcome::Crash;
    o.message = "the process exited with status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                " without returning from the loader";
    return o;
  }
  o.kind = static_cast<Outcome::Kind>(data[0]);
  o.message = data.substr(1);
  return o;
}

namespace {

fs::path placement(Workspace& ws, const Seed& seed) {
  if (seed.target == Target::Spec) return ws.experiments() / seed.spec_family / (seed.spec_stem + ".json");
  return ws.experiments() / seed.file_rel;
}

void check_spec(const fs::path& spec, const harness::SolverRegistry& registry) {
  const harness::Experiment e = harness::load_experiment(spec);
  harness::expand_cases(e, "quick", registry);
  harness::expand_cases(e, "full", registry);
}

}  // namespace

fs::path write_input(Workspace& ws, const Seed& seed, const std::string& text) {
  const fs::path p = placement(ws, seed);
  fs::create_directories(p.parent_path());
  spit(p, text);
  return p;
}

void call_loader(Workspace& ws, const harness::SolverRegistry& registry, const Seed& seed, const fs::path& written) {
  switch (seed.target) {
    case Target::Spec: check_spec(written, registry); break;
    case Target::EulerScene:
    case Target::SphScene:
    case Target::RenderSpecScene:
      check_spec(ws.experiments() / seed.spec_family / (seed.spec_stem + ".json"), registry);
      break;
    case Target::RenderScene:
    case Target::Scn: render::load_scene(written); break;
    case Target::Obj: render::load_obj(written, 1.0, Vec3(0.0)); break;
  }
}

std::vector<std::string> names_for(Workspace&, const Seed& seed, const fs::path& written) {
  if (through_spec(seed.target))
    return {written.string(), written.filename().string()};
  return {written.string()};
}

Outcome check_input(Workspace& ws, const harness::SolverRegistry& registry, const Seed& seed, const std::string& text,
                    const Limits& limits) {
  const fs::path p = placement(ws, seed);
  std::optional<std::string> before;
  std::error_code ec;
  if (fs::is_regular_file(p, ec)) before = slurp(p);
  write_input(ws, seed, text);
  Outcome o;
  try {
    o = run_isolated([&] { call_loader(ws, registry, seed, p); }, names_for(ws, seed, p), limits);
  } catch (...) {
    if (before) spit(p, *before);
    else fs::remove(p, ec);
    throw;
  }
  if (before) spit(p, *before);
  else fs::remove(p, ec);
  return o;
}

// ---------------------------------------------------------------------------------------------
// Regressions and findings

Seed regression_seed(Target target, const fs::path& file) {
  Seed s;
  s.target = target;
  s.label = target_name(target) + "/" + file.filename().string();
  s.text = slurp(file);
  s.ext = file.extension().string();
  const std::string stem = file.stem().string();
  const auto parts = split(stem, "--");
  switch (target) {
    case Target::Spec:
      if (parts.size() < 2) throw std::runtime_error(file.string() + ": expected <family>--<stem>--<tag>.json");
      s.spec_family = parts[0];
      s.spec_stem = parts[1];
      break;
    case Target::EulerScene:
    case Target::SphScene:
    case Target::RenderSpecScene:
      if (parts.size() < 3)
        throw std::runtime_error(file.string() + ": expected <spec family>--<spec stem>--<scene stem>--<tag>" + s.ext);
      s.spec_family = parts[0];
      s.spec_stem = parts[1];
      s.file_rel = std::string("scenes/") +
                   (target == Target::EulerScene ? "euler/" : target == Target::SphScene ? "sph/" : "render/") +
                   parts[2] + s.ext;
      break;
    case Target::RenderScene:
    case Target::Scn:
    case Target::Obj:
      s.file_rel = "scenes/render/" + file.filename().string();
      break;
  }
  return s;
}

std::string expected_outcome(const fs::path& file) {
  const fs::path expect = file.string() + ".expect";
  std::error_code ec;
  if (!fs::is_regular_file(expect, ec)) return "";
  std::string word = slurp(expect);
  while (!word.empty() && std::isspace(static_cast<unsigned char>(word.back()))) word.pop_back();
  return word;
}

std::string regression_file_name(const Seed& seed, const std::string& tag) {
  switch (seed.target) {
    case Target::Spec: return seed.spec_family + "--" + seed.spec_stem + "--" + tag + ".json";
    case Target::EulerScene:
    case Target::SphScene:
    case Target::RenderSpecScene:
      return seed.spec_family + "--" + seed.spec_stem + "--" + fs::path(seed.file_rel).stem().string() + "--" + tag +
             seed.ext;
    case Target::RenderScene:
    case Target::Scn:
    case Target::Obj:
      return "fuzz-" + fs::path(seed.file_rel).stem().string() + "-" + tag + seed.ext;
  }
  return tag;
}

std::string failure_signature(const Outcome& o, const std::string& root) {
  std::string m = o.message;
  if (!root.empty())
    for (std::size_t at = m.find(root); at != std::string::npos; at = m.find(root)) m.replace(at, root.size(), "<ws>");
  if (const auto at = m.find(" (case "); at != std::string::npos) m.resize(at);
  if (const auto at = m.find(", got "); at != std::string::npos) m.resize(at);
  std::string out = kind_name(o.kind) + ": ";
  bool quoted = false;
  for (char c : m) {
    if (c == '"' || c == '\'') {
      quoted = !quoted;
      out += c;
    } else if (quoted) {
      if (out.back() != '*') out += '*';
    } else if (std::isdigit(static_cast<unsigned char>(c))) {
      if (out.back() != '#') out += '#';
    } else {
      out += c;
    }
    if (out.size() > 160) break;
  }
  return out;
}

namespace {

// Splits text into whitespace-separated tokens, each with the whitespace after it.
std::vector<std::string> split_tokens(const std::string& text) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t j = i;
    while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    out.push_back(text.substr(i, j - i));
    i = j;
  }
  return out;
}

// Removes chunks of halving size from `units` while `keeps` holds.
void reduce_units(std::vector<std::string>& units, const std::function<bool(const std::string&)>& keeps) {
  for (std::size_t chunk = std::max<std::size_t>(1, units.size() / 2);; chunk /= 2) {
    for (std::size_t i = 0; i < units.size();) {
      std::vector<std::string> trial(units.begin(), units.begin() + static_cast<std::ptrdiff_t>(i));
      trial.insert(trial.end(), units.begin() + static_cast<std::ptrdiff_t>(std::min(units.size(), i + chunk)),
                   units.end());
      if (trial.size() < units.size() && keeps(join(trial))) units = std::move(trial);
      else i += chunk;
    }
    if (chunk <= 1) break;
  }
}

// Deletes members and items of a JSON document, shallowest first, while `keeps` holds; then
// replaces containers by their first item (unwrapping).
void reduce_json(Json& doc, const std::function<bool(const std::string&)>& keeps) {
  const auto dump = [](const Json& j) { return j.dump(1, ' ', false, Json::error_handler_t::replace); };
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<Json::json_pointer> all;
    std::function<void(const Json&, const Json::json_pointer&)> walk = [&](const Json& j, const Json::json_pointer& here) {
      if (!here.empty()) all.push_back(here);
      if (j.is_object())
        for (auto it = j.begin(); it != j.end(); ++it) walk(*it, here / it.key());
      else if (j.is_array())
        for (std::size_t i = 0; i < j.size(); ++i) walk(j[i], here / i);
    };
    walk(doc, Json::json_pointer());
    // Shallow first; within a depth, later siblings first (array indices of the rest stay valid).
    std::vector<std::pair<std::size_t, Json::json_pointer>> order;
    for (const auto& p : all) {
      std::size_t depth = 0;
      for (auto q = p; !q.empty(); q = q.parent_pointer()) ++depth;
      order.push_back({depth, p});
    }
    std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t k = 0; k < order.size(); ++k) {
      // Within equal depth, visit in reverse.
      std::size_t e = k;
      while (e < order.size() && order[e].first == order[k].first) ++e;
      std::reverse(order.begin() + static_cast<std::ptrdiff_t>(k), order.begin() + static_cast<std::ptrdiff_t>(e));
      k = e - 1;
    }
    for (const auto& [depth, p] : order) {
      if (!doc.contains(p)) continue;
      Json trial = doc;
      Json& parent = trial[p.parent_pointer()];
      if (parent.is_object()) parent.erase(p.back());
      else if (parent.is_array()) parent.erase(static_cast<std::size_t>(std::stoul(p.back())));
      else continue;
      if (keeps(dump(trial))) {
        doc = std::move(trial);
        changed = true;
      }
    }
  }
}

}  // namespace

std::string minimize(Workspace& ws, const harness::SolverRegistry& registry, const Seed& seed, const std::string& text,
                     const Outcome& failure, const Limits& limits, int max_tests) {
  const auto start = std::chrono::steady_clock::now();
  const std::string want = failure_signature(failure, ws.root().string());
  int tests = 0;
  const std::function<bool(const std::string&)> keeps = [&](const std::string& candidate) {
    if (tests >= max_tests || std::chrono::steady_clock::now() - start > std::chrono::seconds(120)) return false;
    ++tests;
    const Outcome o = check_input(ws, registry, seed, candidate, limits);
    return o.kind == failure.kind && failure_signature(o, ws.root().string()) == want;
  };
  std::string best = text;
  if (seed.ext == ".json") {
    // Structurally, when the text is JSON that nlohmann reads and that is not deeply nested.
    int depth = 0, max_depth = 0;
    for (char c : best) {
      if (c == '[' || c == '{') max_depth = std::max(max_depth, ++depth);
      else if (c == ']' || c == '}') --depth;
    }
    if (max_depth < 200) {
      try {
        Json doc = Json::parse(best);
        reduce_json(doc, keeps);
        const std::string printed = doc.dump(1, ' ', false, Json::error_handler_t::replace);
        if (printed.size() <= best.size()) best = printed;
      } catch (const Json::exception&) {
      }
    }
    auto lines = split_lines(best);
    reduce_units(lines, keeps);
    return join(lines);
  }
  auto lines = split_lines(best);
  reduce_units(lines, keeps);
  auto tokens = split_tokens(join(lines));
  reduce_units(tokens, keeps);
  best = join(tokens);
  if (best.size() <= 20000) {
    std::vector<std::string> bytes;
    for (char c : best) bytes.emplace_back(1, c);
    reduce_units(bytes, keeps);
    best = join(bytes);
  }
  return best;
}

}  // namespace lumiflow::fuzz
