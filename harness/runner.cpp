#include "harness/runner.h"

#include <fmt/format.h>

#include <map>

namespace lumiflow::harness {

std::vector<LoadedExperiment> load_experiments(const std::vector<std::filesystem::path>& specs,
                                               const std::string& scale, const SolverRegistry& registry,
                                               const CaseLimits& limits) {
  std::vector<LoadedExperiment> out;
  std::map<std::string, std::filesystem::path> seen;  // results/<name>/ must be one experiment's
  for (const auto& spec : specs) {
    LoadedExperiment l{load_experiment(spec), {}};
    if (auto [it, fresh] = seen.emplace(l.experiment.name, spec); !fresh && it->second != spec)
      throw SpecError(spec, "/name", "expected a name unique among the experiments, but " + it->second.string() +
                                         " is also \"" + l.experiment.name + "\"");
    l.cases = expand_cases(l.experiment, scale, registry, limits);
    out.push_back(std::move(l));
  }
  return out;
}

RunSummary run_experiments(const std::vector<LoadedExperiment>& experiments, const SolverRegistry& registry,
                           const RunOptions& options, std::ostream& log, const std::string& only_case) {
  RunSummary summary;
  int total = 0;
  for (const auto& l : experiments)
    for (const auto& c : l.cases) total += only_case.empty() || c.label == only_case;
  Progress progress(!options.quiet && Progress::stderr_is_terminal());
  int index = 0;
  for (const auto& l : experiments) {
    if (const int removed = remove_leftovers(options.out_dir / l.experiment.name); removed > 0)
      log << fmt::format("cleaned {}/: removed {} director{} left by killed runs\n", l.experiment.name, removed,
                         removed == 1 ? "y" : "ies");
    for (const auto& c : l.cases) {
      if (!only_case.empty() && c.label != only_case) continue;
      const CaseResult r = run_case(l.experiment, c, registry, options, progress, index++, total);
      const char* status = r.status == CaseStatus::Computed ? "done   " : r.status == CaseStatus::Skipped ? "skipped" : "FAILED ";
      log << fmt::format("{} {}/{} [{}] {}\n", status, l.experiment.name, c.label, c.id, r.message);
      for (const auto& w : r.warnings) log << fmt::format("        warning: {}\n", w);
      log.flush();
      switch (r.status) {
        case CaseStatus::Computed: ++summary.computed; break;
        case CaseStatus::Skipped: ++summary.skipped; break;
        case CaseStatus::Failed:
          ++summary.failed;
          summary.failures.push_back(fmt::format("{}/{}: {}", l.experiment.name, c.label, r.message));
          break;
      }
    }
  }
  return summary;
}

}  // namespace lumiflow::harness
