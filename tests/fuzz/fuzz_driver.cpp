// lumiflow_fuzz: the deterministic mutation driver (see fuzz_support.h and README.md).
//
//   lumiflow_fuzz [--target NAME[,NAME...]|all] [--mutants N] [--seed S] [--findings DIR]
//                 [--max-failures K] [--first I] [--only I [--print]] [--replay FILE] [--minimize]
//
// Budget: --mutants N per target; else LUMIFLOW_FUZZ_MUTANTS; else --default-mutants N (what
// ctest passes); else 200. Seed: --seed, else LUMIFLOW_FUZZ_SEED, else 1. Failing mutants are
// written to --findings, else LUMIFLOW_FUZZ_FINDINGS_DIR, else <build>/tests/fuzz/findings, named
// so that they can be copied as they are to tests/fuzz/regressions/<target>/.
// Exit status 0 when no mutant failed the oracle, 1 otherwise, 2 for a usage error.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "app/register_solvers.h"
#include "fuzz_support.h"

#ifndef LUMIFLOW_SOURCE_DIR
#define LUMIFLOW_SOURCE_DIR "."
#endif
#ifndef LUMIFLOW_FUZZ_DEFAULT_FINDINGS
#define LUMIFLOW_FUZZ_DEFAULT_FINDINGS "fuzz-findings"
#endif

using namespace lumiflow;
using namespace lumiflow::fuzz;

namespace {

int usage(const std::string& why) {
  std::cerr << "lumiflow_fuzz: " << why << "\n"
            << "usage: lumiflow_fuzz [--target spec|render_scene|scn|obj|euler_scene|sph_scene|render_spec_scene|all[,...]]\n"
               "                     [--mutants N] [--default-mutants N] [--seed S] [--first I] [--only I [--print]]\n"
               "                     [--findings DIR] [--max-failures K] [--max-hangs K] [--replay FILE] [--minimize] [--source DIR]\n";
  return 2;
}

std::string head(const std::string& s, std::size_t n) { return s.size() <= n ? s : s.substr(0, n) + "..."; }

void write_text(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<Target> targets(std::begin(kAllTargets), std::end(kAllTargets));
  long long mutants = -1, default_mutants = 200, first = 0, only = -1;
  std::uint64_t seed = 1;
  if (const char* v = std::getenv("LUMIFLOW_FUZZ_SEED")) seed = std::strtoull(v, nullptr, 10);
  fs::path findings = LUMIFLOW_FUZZ_DEFAULT_FINDINGS;
  if (const char* v = std::getenv("LUMIFLOW_FUZZ_FINDINGS_DIR"); v && *v) findings = v;
  fs::path source = LUMIFLOW_SOURCE_DIR, replay;
  int max_hangs = 5, max_failures = 1000;
  bool do_minimize = false, print = false;

  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--target") {
        targets.clear();
        std::stringstream ss(value());
        for (std::string name; std::getline(ss, name, ',');) {
          if (name == "all") targets.assign(std::begin(kAllTargets), std::end(kAllTargets));
          else if (auto t = target_from_name(name)) targets.push_back(*t);
          else return usage("unknown target \"" + name + "\"");
        }
      } else if (a == "--mutants") mutants = std::stoll(value());
      else if (a == "--default-mutants") default_mutants = std::stoll(value());
      else if (a == "--seed") seed = std::stoull(value());
      else if (a == "--first") first = std::stoll(value());
      else if (a == "--only") only = std::stoll(value());
      else if (a == "--findings") findings = value();
      else if (a == "--max-failures") max_failures = std::stoi(value());
      else if (a == "--max-hangs") max_hangs = std::stoi(value());
      else if (a == "--replay") replay = value();
      else if (a == "--source") source = value();
      else if (a == "--minimize") do_minimize = true;
      else if (a == "--print") print = true;
      else return usage("unknown option " + a);
    } catch (const std::exception& e) {
      return usage(e.what());
    }
  }
  if (mutants < 0) {
    if (const char* v = std::getenv("LUMIFLOW_FUZZ_MUTANTS"); v && *v) mutants = std::atoll(v);
    else mutants = default_mutants;
  }

  const Limits limits = Limits::from_env();
  const harness::SolverRegistry registry = make_registry();
  Workspace ws(source);
  const std::string root = ws.root().string();

  if (!replay.empty()) {
    if (targets.size() != 1) return usage("--replay needs one --target");
    const Seed s = regression_seed(targets[0], replay);
    const Outcome o = check_input(ws, registry, s, s.text, limits);
    std::cout << s.label << ": " << kind_name(o.kind) << (o.message.empty() ? "" : ": " + o.message) << "\n";
    const std::string want = expected_outcome(replay);
    if (!want.empty() && want != kind_name(o.kind)) {
      std::cout << s.label << ": expected " << want << " (" << replay.string() << ".expect)\n";
      return 1;
    }
    return o.failed() ? 1 : 0;
  }

  std::cout << "lumiflow_fuzz: seed " << seed << ", " << (only >= 0 ? 1 : mutants) << " mutant(s) per target, watchdog "
            << limits.timeout_s << " s, memory limit " << limits.memory_mb << " MiB, findings in " << findings.string()
            << "\n";
  const auto t_all = std::chrono::steady_clock::now();
  int total_failures = 0;
  struct Finding {
    int count = 0;
    std::string example;
    std::vector<long long> indices;
  };
  std::map<std::string, Finding> signatures;  // "target: signature" -> what and where

  for (Target target : targets) {
    const std::string tname = target_name(target);
    const std::vector<Seed> seeds = ws.seeds(target);
    if (seeds.empty()) {
      std::cout << tname << ": no seed inputs found, skipped\n";
      continue;
    }
    // The seeds themselves should load: otherwise every mutant only tests an early error.
    if (only < 0)
      for (const Seed& s : seeds) {
        const Outcome o = check_input(ws, registry, s, s.text, limits);
        if (o.kind != Outcome::Accepted)
          std::cout << "  note: seed " << s.label << " does not load: " << kind_name(o.kind) << ": "
                    << head(o.message, 300) << "\n";
      }

    const auto t0 = std::chrono::steady_clock::now();
    std::map<Outcome::Kind, long long> counts;
    int failures = 0, hangs = 0;
    std::map<std::string, int> saved_per_signature;
    const long long begin = only >= 0 ? only : first, end = only >= 0 ? only + 1 : first + mutants;
    for (long long index = begin; index < end; ++index) {
      std::size_t seed_index = 0;
      const std::string text = make_mutant(target, seeds, seed, static_cast<std::uint64_t>(index), seed_index);
      const Seed& s = seeds[seed_index];
      if (print) std::cout.write(text.data(), static_cast<std::streamsize>(text.size())) << "\n";
      const Outcome o = check_input(ws, registry, s, text, limits);
      ++counts[o.kind];
      if (only >= 0)
        std::cout << tname << " #" << index << " (from " << s.label << "): " << kind_name(o.kind)
                  << (o.message.empty() ? "" : ": " + head(o.message, 2000)) << "\n";
      if (!o.failed()) continue;

      ++failures;
      hangs += o.kind == Outcome::Hang;
      const std::string sig = failure_signature(o, root);
      const std::string tag = kind_name(o.kind) + "-s" + std::to_string(seed) + "-m" + std::to_string(index);
      const fs::path file = findings / tname / regression_file_name(s, tag);
      auto& sigentry = signatures[tname + ": " + sig];
      ++sigentry.count;
      if (sigentry.indices.size() < 12) sigentry.indices.push_back(index);
      const int nth = saved_per_signature[sig]++;
      if (nth < 3) {
        write_text(file, text);
        std::ostringstream note;
        note << "target: " << tname << "\nfrom: " << s.label << "\nmutant: seed " << seed << " index " << index
             << "\noutcome: " << kind_name(o.kind) << "\nmessage: " << o.message << "\nreproduce: lumiflow_fuzz --target "
             << tname << " --seed " << seed << " --only " << index << "\nreplay: lumiflow_fuzz --target " << tname
             << " --replay " << file.string() << "\n";
        write_text(fs::path(file.string() + ".txt"), note.str());
        if (sigentry.example.empty()) sigentry.example = file.string();
        if (do_minimize && o.kind != Outcome::Hang) {  // a hang costs the watchdog per try
          const std::string small = minimize(ws, registry, s, text, o, limits);
          write_text(findings / tname / ("min-" + file.filename().string()), small);
        }
      }
      if (nth < 3)
        std::cout << "FAIL " << tname << " #" << index << " (from " << s.label << "): " << kind_name(o.kind) << ": "
                  << head(o.message, 300) << "\n     -> " << file.string() << "\n";
      // Hangs cost the watchdog's time each: stop a target after a few (and after many failures).
      if (only < 0 && (hangs >= max_hangs || failures >= max_failures)) {
        std::cout << tname << ": stopping after " << failures << " failures, " << hangs
                  << " of them hangs (--max-failures " << max_failures << ", --max-hangs " << max_hangs << ")\n";
        break;
      }
    }
    total_failures += failures;
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << tname << ": " << (end - begin) << " mutants from " << seeds.size() << " seeds in " << secs << " s:";
    for (const auto& [k, n] : counts) std::cout << " " << kind_name(k) << " " << n;
    std::cout << "\n" << std::flush;
  }

  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
  if (!signatures.empty()) {
    std::cout << "\ndistinct failures (target: kind: message with digits as #):\n";
    for (const auto& [sig, entry] : signatures) {
      std::cout << "  " << entry.count << "x " << head(sig, 220) << "\n      e.g. " << entry.example << "\n      mutants:";
      for (long long i : entry.indices) std::cout << " " << i;
      std::cout << (entry.count > static_cast<int>(entry.indices.size()) ? " ...\n" : "\n");
    }
  }
  std::cout << "lumiflow_fuzz: " << total_failures << " failing mutant(s), " << secs << " s\n";
  return total_failures == 0 ? 0 : 1;
}
