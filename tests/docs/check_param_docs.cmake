cmake_minimum_required(VERSION 3.25)
# Fails when docs/parameters.md is not what the code documents today, or when a solver reads
# a key that its table does not document (or documents a key it never reads).
execute_process(COMMAND ${LUMIFLOW} list --solvers --params --markdown
                OUTPUT_VARIABLE generated ERROR_VARIABLE problems RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the parameter documentation has problems (exit ${rc}):\n${problems}")
endif()
file(READ ${SOURCE_DIR}/docs/parameters.md shipped)
if(NOT generated STREQUAL shipped)
  message(FATAL_ERROR "docs/parameters.md is stale: regenerate it with scripts/update-param-docs.sh")
endif()
