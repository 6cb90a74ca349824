#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <fstream>
#include <string>

#include "harness/build_info.h"

namespace lumiflow::harness {

namespace {
std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}
}  // namespace

Json provenance_json() {
  const BuildInfo& b = build_info();
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  return {
      {"lumiflow_version", b.version},
      {"git_commit", b.git_commit},
      {"git_dirty", b.git_dirty},
      {"compiler", b.compiler},
      {"compiler_flags", b.flags},
      {"build_type", b.build_type},
      {"cpu_model", cpu_model()},
      {"hardware_threads", static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN))},
      {"hostname", host},
      {"dependencies",
       {{"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_MINOR) +
                              "." + std::to_string(NLOHMANN_JSON_VERSION_PATCH)},
        {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                      std::to_string(EIGEN_MINOR_VERSION)},
        {"fmt", std::to_string(FMT_VERSION / 10000) + "." + std::to_string(FMT_VERSION / 100 % 100) + "." +
                    std::to_string(FMT_VERSION % 100)},
        {"cli11", CLI11_VERSION},
        {"valijson", b.valijson_version},
        {"stb", b.stb_version}}},
  };
}

}  // namespace lumiflow::harness
