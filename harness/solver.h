// The plug-in interface between the harness and the solvers.
//
// A solver is a name, a version, a parameter struct and a run function:
//
//   struct MyParams {                       // plain struct, documented defaults and units
//     int spp = 16;                         // samples per pixel
//     void read(ParamReader& r) { r.get("spp", spp); r.check("spp", spp > 0, "a positive integer"); r.finish(); }
//   };
//   void run_my(const MyParams& p, CaseContext& ctx) { ...; ctx.out.metric("rmse", e); }
//   registry.add(make_solver<MyParams>("my_solver", "render", 1, "what it computes", run_my));
//
// The harness validates every case's parameters (by reading them) before anything runs,
// gives the run function its outputs and progress, and writes the run store. Bump the
// version whenever a change alters results: it is part of every case id. A parameter struct
// may also declare the shared artifacts its case needs (`void artifacts(ArtifactNeeds&) const`,
// see artifact.h); the run function reads them with ctx.artifact(name).
#pragma once
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/csv.h"
#include "core/image.h"
#include "core/param_reader.h"
#include "harness/artifact.h"
#include "harness/fields/grid_frame.h"
#include "harness/fields/particle_frame.h"
#include "harness/progress.h"

namespace lumiflow::harness {

// A scene file as a case used it: its JSON after the spec's overrides, the file it was read
// from and the values the overrides replaced (core/json_overrides.h: JSON pointer into the
// scene -> value; empty without overrides).
struct UsedScene {
  std::filesystem::path file;
  Json document;
  Json overridden = Json::object();
};

// How an image's values become PNG bytes (the PFM always holds the raw values).
enum class Display { Linear, Sqrt, Srgb };

// How an animation's frames are played and what they show (the manifest and the report's
// caption say it).
struct AnimationStyle {
  int fps = 30;      // frames per second of the video
  std::string view;  // what a frame shows ("the particles from the side, coloured by density")
};

// Where the frames of the animation outputs go while the case runs: the run store's video
// encoder (harness/video/animation_writer.h), which encodes each frame as it comes.
class AnimationSink {
 public:
  virtual ~AnimationSink() = default;
  virtual void frame(const std::string& name, const Image& frame, double time, const AnimationStyle& style) = 0;
};

// Everything a case produces. Metrics, series and images are deterministic results (same
// bits for any thread count); timings are not, and go to a file of their own.
class CaseOutputs {
 public:
  void metric(const std::string& name, double value);
  // `wall_s` and `cpu_s` are the harness's own (the whole case, per repetition).
  void timing(const std::string& name, double seconds);
  void series(const std::string& name, Series series);
  void image(const std::string& name, Image image, Display display = Display::Linear);
  // A Monte Carlo image with the per-pixel variance of its mean, for statistical goldens.
  void image_with_variance(const std::string& name, Image mean, Image variance_of_mean,
                           Display display = Display::Linear);
  // Something the user should know that does not stop the case (an importer dropping an
  // unsupported light, a degenerate triangle skipped): printed in the run log and recorded
  // in the manifest under "warnings".
  void warning(std::string text) { warnings_.push_back(std::move(text)); }
  // Field outputs (spec outputs.fields; give them only when CaseContext::wants says so):
  // particle frames become VTK files `<name>_<k>.vtu` and a collection `<name>.pvd`; 3D grid
  // frames OpenVDB files `<name>_<k>.vdb`, k = 0, 1, … in the order given.
  void particles(const std::string& name, ParticleFrame frame);
  void grid(const std::string& name, GridFrame frame);
  // Animation outputs (spec outputs.animations; give frames only when
  // CaseContext::wants_animation says so): each frame, an RGB image with display values in
  // [0, 1] as the PNG stills have, at simulated `time`, goes at once to the sink, which makes
  // the video `<name>.mp4`; nothing is kept here. Without a sink (a repetition after the
  // first, which makes the same frames) the frames are dropped.
  void animation_frame(const std::string& name, const Image& frame, double time, const AnimationStyle& style) {
    check_name(name);
    if (animation_sink_) animation_sink_->frame(name, frame, time, style);
  }
  void set_animation_sink(AnimationSink* sink) { animation_sink_ = sink; }
  // A scene the case read, as it used it: written as `<name>.json` beside the other outputs
  // and listed in the manifest under "scenes" (its file, its source, the values overridden).
  void scene(const std::string& name, UsedScene scene) {
    check_name(name);
    for (const char* own : {"manifest", "metrics", "timings"})
      if (name == own) throw std::invalid_argument("scene output '" + name + "' would replace the case's " + own + ".json");
    scenes_[name] = std::move(scene);
  }

  struct ImageEntry {
    Image image;
    Image variance;  // empty unless given
    Display display = Display::Linear;
  };
  const std::map<std::string, double>& metrics() const { return metrics_; }
  const std::map<std::string, double>& timings() const { return timings_; }
  const std::map<std::string, Series>& all_series() const { return series_; }
  const std::map<std::string, ImageEntry>& images() const { return images_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  const std::map<std::string, std::vector<ParticleFrame>>& particle_frames() const { return particles_; }
  const std::map<std::string, std::vector<GridFrame>>& grid_frames() const { return grids_; }
  const std::map<std::string, UsedScene>& scenes() const { return scenes_; }

 private:
  static void check_name(const std::string& name);
  std::map<std::string, double> metrics_;
  std::map<std::string, double> timings_;
  std::map<std::string, Series> series_;
  std::map<std::string, ImageEntry> images_;
  std::vector<std::string> warnings_;
  std::map<std::string, std::vector<ParticleFrame>> particles_;
  std::map<std::string, std::vector<GridFrame>> grids_;
  AnimationSink* animation_sink_ = nullptr;
  std::map<std::string, UsedScene> scenes_;
};

struct CaseContext {
  int threads = 1;                    // the loops' thread count (core/parallel.h) is already set to this
  std::uint64_t rng_seed = 0;         // base seed of the random number streams (spec key rng_seed)
  std::string scale = "quick";        // "quick" or "full"
  std::filesystem::path spec_dir;     // directory of the spec file
  CaseOutputs& out;
  Progress& progress;
  const std::map<std::string, StoredArtifact>* artifacts = nullptr;  // by the names the driver gave them
  std::vector<std::string> fields{};  // the field outputs the spec asks for: "exr", "vdb", "vtk"
  std::vector<std::string> animations{};  // the animation outputs the spec asks for (outputs.animations)

  // Whether the spec asks for field output `format`: a driver collects frames only then.
  bool wants(std::string_view format) const { return std::find(fields.begin(), fields.end(), format) != fields.end(); }
  // Whether the spec asks for animation `name`: a driver renders its frames only then.
  bool wants_animation(std::string_view name) const {
    return std::find(animations.begin(), animations.end(), name) != animations.end();
  }

  // The stored outputs of an artifact the parameters declared (artifact.h); throws
  // std::logic_error for a name they did not declare.
  const StoredArtifact& artifact(const std::string& name) const;
};

struct SolverInfo {
  std::string name;
  std::string family;
  int version = 1;
  std::string summary;
  std::function<void(ParamReader&)> validate;
  // What the harness calls at validate time: validate, and collect the shared artifacts the
  // case needs (the parameter struct's `artifacts(ArtifactNeeds&) const`, when it has one).
  std::function<void(ParamReader&, ArtifactNeeds&)> validate_case;
  std::function<void(ParamReader&, CaseContext&)> run;
};

template <class Params>
SolverInfo make_solver(std::string name, std::string family, int version, std::string summary,
                       void (*run)(const Params&, CaseContext&)) {
  SolverInfo info;
  info.name = std::move(name);
  info.family = std::move(family);
  info.version = version;
  info.summary = std::move(summary);
  info.validate = [](ParamReader& r) {
    Params p;
    p.read(r);
  };
  info.validate_case = [](ParamReader& r, ArtifactNeeds& needs) {
    Params p;
    p.read(r);
    if constexpr (requires(const Params& q, ArtifactNeeds& n) { q.artifacts(n); }) p.artifacts(needs);
  };
  info.run = [run](ParamReader& r, CaseContext& ctx) {
    Params p;
    p.read(r);
    run(p, ctx);
  };
  return info;
}

// Built once by the program (see app/register_solvers.cpp) and passed down; not a global.
class SolverRegistry {
 public:
  void add(SolverInfo info);
  const SolverInfo* find(const std::string& name) const;
  std::vector<const SolverInfo*> all() const;

 private:
  std::map<std::string, SolverInfo> solvers_;
};

}  // namespace lumiflow::harness
