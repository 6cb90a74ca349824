# Build provenance: the git commit, the dirty flag, compiler and flags, written into a
# generated source on every build (the file is only touched when its content changes).
set(LUMIFLOW_BUILD_INFO_CPP ${CMAKE_BINARY_DIR}/generated/build_info.cpp)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
set(LUMIFLOW_CXX_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}} -Wall -Wextra -ffp-contract=off -fno-fast-math")
if(LUMIFLOW_NATIVE AND LUMIFLOW_HAS_MARCH_NATIVE)
  string(APPEND LUMIFLOW_CXX_FLAGS " -march=native")
endif()
if(LUMIFLOW_SANITIZE)
  string(APPEND LUMIFLOW_CXX_FLAGS " -fsanitize=address,undefined")
endif()
execute_process(COMMAND dpkg-query -W -f=${version} libvalijson-dev
  OUTPUT_VARIABLE LUMIFLOW_VALIJSON_VERSION ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
execute_process(COMMAND dpkg-query -W -f=${version} libstb-dev
  OUTPUT_VARIABLE LUMIFLOW_STB_VERSION ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
add_custom_target(lumiflow_build_info
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DOUTPUT=${LUMIFLOW_BUILD_INFO_CPP}
    -DVERSION=${PROJECT_VERSION}
    "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
    "-DFLAGS=${LUMIFLOW_CXX_FLAGS}"
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    "-DVALIJSON_VERSION=${LUMIFLOW_VALIJSON_VERSION}"
    "-DSTB_VERSION=${LUMIFLOW_STB_VERSION}"
    -P ${CMAKE_SOURCE_DIR}/cmake/WriteBuildInfo.cmake
  BYPRODUCTS ${LUMIFLOW_BUILD_INFO_CPP}
  COMMENT "Recording build provenance")
