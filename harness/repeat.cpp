#include "harness/repeat.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace lumiflow::harness {

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The index of the first value whose bits differ, or -1.
std::ptrdiff_t first_different_value(const Image& a, const Image& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(a.data() + i, b.data() + i, sizeof(float)) != 0) return static_cast<std::ptrdiff_t>(i);
  return -1;
}

std::string image_difference(const std::string& what, const Image& a, const Image& b) {
  if (!a.same_shape(b))
    return fmt::format("{}: {}×{}×{} against {}×{}×{}", what, a.width(), a.height(), a.channels(), b.width(), b.height(),
                       b.channels());
  const std::ptrdiff_t i = first_different_value(a, b);
  if (i < 0) return "";
  return fmt::format("{}: value {} is {:.9g} against {:.9g}", what, i, a.data()[i], b.data()[i]);
}

template <class Map, class Describe>
std::string keys_difference(const std::string& kind, const Map& a, const Map& b, Describe differs) {
  for (const auto& [name, value] : a) {
    const auto it = b.find(name);
    if (it == b.end()) return fmt::format("{} '{}' is missing from one of them", kind, name);
    if (std::string d = differs(name, value, it->second); !d.empty()) return d;
  }
  for (const auto& [name, value] : b)
    if (!a.count(name)) return fmt::format("{} '{}' is missing from one of them", kind, name);
  return "";
}

}  // namespace

std::string first_difference(const CaseOutputs& a, const CaseOutputs& b) {
  std::string d = keys_difference("metric", a.metrics(), b.metrics(), [](const std::string& name, double x, double y) {
    return same_bits(x, y) ? std::string() : fmt::format("metric '{}': {:.17g} against {:.17g}", name, x, y);
  });
  if (d.empty())
    d = keys_difference("series", a.all_series(), b.all_series(), [](const std::string& name, const Series& x, const Series& y) {
      return x.to_csv() == y.to_csv() ? std::string() : fmt::format("series '{}' differs", name);
    });
  if (d.empty())
    d = keys_difference("image", a.images(), b.images(),
                        [](const std::string& name, const CaseOutputs::ImageEntry& x, const CaseOutputs::ImageEntry& y) {
                          std::string s = image_difference("image '" + name + "'", x.image, y.image);
                          if (s.empty()) s = image_difference("the variance of image '" + name + "'", x.variance, y.variance);
                          return s;
                        });
  if (d.empty() && a.warnings() != b.warnings()) d = "the warnings differ";
  return d;
}

std::array<double, 3> load_average() {
  std::array<double, 3> load{0, 0, 0};
  if (::getloadavg(load.data(), 3) != 3) load = {0, 0, 0};
  return load;
}

Json timing_statistics(const std::vector<double>& runs) {
  if (runs.empty()) throw std::logic_error("timing_statistics of no runs");
  std::vector<double> sorted = runs;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  return {{"median", median}, {"min", sorted.front()}, {"max", sorted.back()}, {"runs", runs}};
}

void TimingRuns::add(const CaseOutputs& out, double wall_seconds, double cpu_seconds) {
  runs_["wall_s"].push_back(wall_seconds);
  runs_["cpu_s"].push_back(cpu_seconds);
  for (const auto& [name, seconds] : out.timings()) runs_[name].push_back(seconds);
}

Json TimingRuns::summary() const {
  Json out = Json::object();
  for (const auto& [name, runs] : runs_) out[name] = timing_statistics(runs);
  return out;
}

Json TimingRuns::document(int repeat, const std::array<double, 3>& load_before,
                          const std::array<double, 3>& load_after) const {
  return {{"repeat", repeat}, {"load_average", {{"before", load_before}, {"after", load_after}}}, {"timings", summary()}};
}

int stored_repeat(const Json& timings) {
  if (timings.is_object() && timings.contains("repeat") && timings["repeat"].is_number_integer() &&
      timings.contains("timings"))
    return timings["repeat"].get<int>();
  return 1;
}

}  // namespace lumiflow::harness
