// main() of every benchmark program: Google Benchmark's own, plus the build's provenance in the
// JSON context (lumiflow_commit, lumiflow_dirty, lumiflow_compiler, lumiflow_flags), which
// scripts/bench.sh records in the history with each run.
#include <benchmark/benchmark.h>

#include "harness/build_info.h"

int main(int argc, char** argv) {
  const auto& b = lumiflow::harness::build_info();
  benchmark::AddCustomContext("lumiflow_commit", b.git_commit);
  benchmark::AddCustomContext("lumiflow_dirty", b.git_dirty ? "true" : "false");
  benchmark::AddCustomContext("lumiflow_compiler", b.compiler);
  benchmark::AddCustomContext("lumiflow_flags", b.flags);
  benchmark::AddCustomContext("lumiflow_build_type", b.build_type);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
