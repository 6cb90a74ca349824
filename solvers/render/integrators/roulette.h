// Russian roulette (Arvo & Kirk 1990; pbrt-v4 §13.1.4), three variants and none:
//   none        never stop early (paths end at the depth cap)
//   uncompensated  the seed report's: at every call stop with probability stop_p (1e-4), no
//               compensation — biased (energy is lost with probability stop_p per call)
//   fixed       from depth min_depth on, stop with probability q and divide survivors by 1 − q
//   throughput  from depth min_depth on, q = max(0, 1 − max component of the path
//               throughput β) and divide by 1 − q (pbrt-v4's rule)
// The two compensated variants are unbiased: E[X / (1 − q) · 1{survive}] = E[X].
#pragma once
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "core/param_reader.h"
#include "core/rng.h"
#include "core/vec.h"
#include "render/choices.h"
#include "render/limits.h"
#include "render/scene/number_text.h"

namespace lumiflow::render {

enum class RouletteKind { None, Uncompensated, Fixed, Throughput };

struct RouletteParams {
  RouletteKind kind = RouletteKind::None;
  double stop_p = 1e-4;  // uncompensated: stop probability per call
  double q = 0.25;       // fixed: stop probability per bounce
  int min_depth = 3;     // fixed/throughput: first depth at which roulette may stop a path

  void read(ParamReader& r, const std::string& prefix);
};

// The roulette variants. roulette_study names a setting in one string, "<name>[:<number>]":
// `set` applies it (number: the part after the colon, if any) and returns "" or, when the
// variant does not take that number, what it expected; `number` names what the number sets.
struct RouletteChoice {
  std::string_view name;
  std::string_view description;
  RouletteKind value;
  std::string_view number;
  std::string (*set)(RouletteParams& p, std::optional<double> number);
};

inline constexpr RouletteChoice kRouletteChoices[] = {
    {"none", "never stop early (paths end at the depth cap)", RouletteKind::None, "",
     [](RouletteParams& p, std::optional<double>) -> std::string {
       p.kind = RouletteKind::None;
       return "";
     }},
    {"uncompensated", "the seed report's: stop with stop_p at every call, no compensation (biased)",
     RouletteKind::Uncompensated,
     "stop_p",
     [](RouletteParams& p, std::optional<double> v) -> std::string {
       p.kind = RouletteKind::Uncompensated;
       p.stop_p = v.value_or(RouletteParams{}.stop_p);
       return "";
     }},
    {"fixed", "from min_depth on, stop with q and divide survivors by 1 - q", RouletteKind::Fixed, "q",
     [](RouletteParams& p, std::optional<double> v) -> std::string {
       p.kind = RouletteKind::Fixed;
       p.q = v.value_or(RouletteParams{}.q);
       return "";
     }},
    {"throughput", "from min_depth on, q = 1 - max component of the throughput (pbrt-v4)", RouletteKind::Throughput,
     "min_depth",
     [](RouletteParams& p, std::optional<double> v) -> std::string {
       if (v && !(*v == std::floor(*v) && *v >= 0 && *v <= kMaxDepth))
         return "throughput:<min_depth> with an integer depth in [0, " + std::to_string(kMaxDepth) + "]";
       p.kind = RouletteKind::Throughput;
       if (v) p.min_depth = static_cast<int>(*v);
       return "";
     }},
};

// The keys RouletteParams::read reads with an empty prefix.
inline constexpr ParamDoc kRouletteDocs[] = {
    {"roulette", "", "Russian roulette: none, uncompensated (the seed report's, biased), fixed (q after min_depth, compensated), "
                     "throughput (pbrt-v4's q = 1 - max throughput, compensated)"},
    {"roulette_stop_p", "", "uncompensated: stop probability at every call"},
    {"roulette_q", "", "fixed: stop probability per bounce from roulette_min_depth on"},
    {"roulette_min_depth", "", "fixed and throughput: the first depth at which a path may be stopped"},
};

inline void RouletteParams::read(ParamReader& r, const std::string& prefix) {
  if (prefix.empty()) r.document(kRouletteDocs);
  r.get_enum(prefix + "roulette", kind, choice_names(kRouletteChoices));
  r.get(prefix + "roulette_stop_p", stop_p).get(prefix + "roulette_q", q).get(prefix + "roulette_min_depth", min_depth);
  r.check(prefix + "roulette_stop_p", stop_p >= 0 && stop_p < 1, "a probability in [0, 1)");
  r.check(prefix + "roulette_q", q >= 0 && q < 1, "a probability in [0, 1)");
  r.check(prefix + "roulette_min_depth", min_depth >= 0, "a depth >= 0");
}

// Applies a roulette setting written as one string, "<name>[:<number>]" (e.g.
// "uncompensated:1e-4", "fixed:0.25", "throughput:3"), to `p`. Returns "" or, when the text
// is not such a setting, what was expected (for ParamReader::check).
inline std::string apply_roulette_setting(const std::string& text, RouletteParams& p) {
  const auto colon = text.find(':');
  const std::string name = text.substr(0, colon);
  std::optional<double> number;
  if (colon != std::string::npos && colon + 1 < text.size()) {
    std::string problem;
    number = parse_double(text.substr(colon + 1), problem);  // all of it: "0.5abc" is not 0.5
    if (!number) return "\"<kind>[:<number>]\" (after the colon: " + problem + ")";
  }
  std::string forms;
  const RouletteChoice* choice = nullptr;
  for (const RouletteChoice& c : kRouletteChoices) {
    forms += (forms.empty() ? "" : ", ") + std::string(c.name) + (c.number.empty() ? "" : ":<" + std::string(c.number) + ">");
    if (c.name == name) choice = &c;
  }
  if (!choice) return "one of " + forms;
  if (std::string expected = choice->set(p, number); !expected.empty()) return expected;
  if (!(p.stop_p >= 0 && p.stop_p < 1 && p.q >= 0 && p.q < 1 && p.min_depth >= 0))
    return "a probability in [0, 1) or a depth >= 0";
  return "";
}

// The roulette weight at `depth` for a path of throughput `beta`: 0 when the path stops,
// otherwise the factor its estimate is multiplied by (1/(1 − q); 1 for the seed variant).
// Draws a random number only when roulette is active at this depth.
inline double roulette_weight(const RouletteParams& p, int depth, const Vec3& beta, Rng& rng) {
  switch (p.kind) {
    case RouletteKind::None: return 1.0;
    case RouletteKind::Uncompensated: return rng.uniform() < p.stop_p ? 0.0 : 1.0;
    case RouletteKind::Fixed:
      if (depth < p.min_depth) return 1.0;
      return rng.uniform() < p.q ? 0.0 : 1.0 / (1.0 - p.q);
    case RouletteKind::Throughput: {
      if (depth < p.min_depth) return 1.0;
      const double q = std::max(0.0, 1.0 - max_component(beta));
      if (q <= 0.0) return 1.0;
      return rng.uniform() < q ? 0.0 : 1.0 / (1.0 - q);
    }
  }
  return 1.0;
}

}  // namespace lumiflow::render
