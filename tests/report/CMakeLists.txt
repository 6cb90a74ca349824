# The report pipeline end to end: every shipped experiment's quick cases (reused from the
# golden tests when complete) through report/make_report.py, which fails when a figure
# module fails or an experiment has no results.
add_test(NAME report.index_html
  COMMAND ${CMAKE_COMMAND} -E env
    bash -c "'$<TARGET_FILE:lumiflow>' run experiments --scale quick --out '${CMAKE_BINARY_DIR}/golden-results' --quiet && ${LUMIFLOW_PYTHON} report/make_report.py --force --results '${CMAKE_BINARY_DIR}/golden-results' --out '${CMAKE_BINARY_DIR}/report-test' && grep -q 'id=\"fresnel\"' '${CMAKE_BINARY_DIR}/report-test/index.html'"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# After the golden tests (which compute the same cases), alone.
get_property(golden_tests GLOBAL PROPERTY LUMIFLOW_GOLDEN_TESTS)
set_tests_properties(report.index_html PROPERTIES LABELS "golden" RUN_SERIAL TRUE DEPENDS "${golden_tests}")

# The same report opened in headless Chromium: no broken image, no console or script error, no
# page or section block wider than the body; the top of the page is kept as a screenshot.
add_test(NAME report.browser
  COMMAND ${LUMIFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/browser_check.py ${CMAKE_BINARY_DIR}/report-test
          --screenshot ${CMAKE_BINARY_DIR}/report-test/screenshot-top.png)
set_tests_properties(report.browser PROPERTIES LABELS "golden" DEPENDS report.index_html)
# The field outputs of that store (VTK, OpenVDB, OpenEXR) read back by independent readers
# (meshio, pyopenvdb) and checked against the cases' metrics.
add_test(NAME report.field_outputs
  COMMAND ${LUMIFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/field_outputs_test.py ${CMAKE_BINARY_DIR}/golden-results)
set_tests_properties(report.field_outputs PROPERTIES LABELS "golden" DEPENDS report.index_html)
# The browser check itself: a page with each fault fails naming it, the page without them passes.
add_test(NAME report.browser_check COMMAND ${LUMIFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/browser_check_test.py)
set_tests_properties(report.browser_check PROPERTIES LABELS "unit")

# The cost–accuracy helpers of the report (Pareto front, cheapest setting per error bound).
add_test(NAME report.cost_accuracy COMMAND ${LUMIFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cost_accuracy_test.py)
set_tests_properties(report.cost_accuracy PROPERTIES LABELS "unit")
add_test(NAME report.read_timings COMMAND ${LUMIFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/read_timings_test.py)
set_tests_properties(report.read_timings PROPERTIES LABELS "unit")
add_test(NAME report.current_sweep COMMAND ${LUMIFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/current_sweep_test.py)
set_tests_properties(report.current_sweep PROPERTIES LABELS "unit")
add_test(NAME report.regenerate_command COMMAND ${LUMIFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/regenerate_command_test.py)
set_tests_properties(report.regenerate_command PROPERTIES LABELS "unit")
# A case with a video (animation_frames set) gets it embedded in the report as a <video> that
# Chromium decodes and the browser check passes; a case without gets none. Runs the lumiflow
# program, the report twice and Chromium twice, hence the label slow.
add_test(NAME report.video_embed COMMAND ${LUMIFLOW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/video_embed_test.py $<TARGET_FILE:lumiflow>)
set_tests_properties(report.video_embed PROPERTIES LABELS "slow" TIMEOUT 300)
