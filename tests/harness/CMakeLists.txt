lumiflow_add_test_suite(lumiflow_harness_tests unit artifact_test.cpp repeat_test.cpp spec_test.cpp hostile_spec_test.cpp free_cores_test.cpp run_store_test.cpp golden_test.cpp cli_test.cpp sha256_test.cpp atomic_file_test.cpp
  USES_CLI LINKS lumiflow_harness)
# The field files read back through the formats' own libraries (which the program loads only
# as a plugin; the test links them to read).
lumiflow_add_test_suite(lumiflow_field_tests unit fields_test.cpp LINKS lumiflow_harness lumiflow_field_libraries)
lumiflow_add_test_suite(lumiflow_harness_parallel_tests unit store_lock_test.cpp parallel_run_test.cpp
  USES_CLI LINKS lumiflow_harness)
# The parallel runner in the test's own process (its workers are forked from it), with test solvers.
lumiflow_add_test_suite(lumiflow_parallel_runner_tests unit parallel_runner_test.cpp LINKS lumiflow_harness)
# The workflow engines on a quick sweep with a shared artifact: Snakemake (workflow/Snakefile and
# plan's Snakefile), and a single-node Slurm cluster this machine starts (as root). Each
# installs what it is missing (scripts/install-deps.sh --workflows).
foreach(engine snakemake slurm)
  add_test(NAME workflow.${engine}
           COMMAND bash ${LUMIFLOW_TESTS_DIR}/scripts/${engine}_test.sh $<TARGET_FILE:lumiflow>
                   ${PROJECT_SOURCE_DIR}/experiments/render/roulette.json)
  set_tests_properties(workflow.${engine} PROPERTIES LABELS "slow" TIMEOUT 900)
endforeach()
# The animation output: the encoder on synthetic frames read back by ffprobe, and tiny SPH and
# smoke cases through the lumiflow program (ffmpeg from scripts/install-deps.sh).
lumiflow_add_test_suite(lumiflow_video_tests unit video_encoder_test.cpp video_run_test.cpp
  USES_CLI LINKS lumiflow_harness)
