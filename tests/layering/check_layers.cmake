cmake_minimum_required(VERSION 3.25)
# Fails when a library includes a header of a layer above it or beside it:
#   core    includes only core
#   view    core, view
#   render  core, view, render          euler  core, euler          sph  core, sph
#   harness core, harness
#   a family's drivers/ may also include view and the harness.
# The build enforces most of this already (a family library has no harness include path);
# this check also catches a family reaching into another family through the shared path.
set(allowed_core "core")
set(allowed_view "core;view")
set(allowed_render "core;view;render")
set(allowed_euler "core;euler")
set(allowed_sph "core;sph")
set(allowed_harness "core;harness")
set(violations "")
foreach(layer core view render euler sph harness)
  if(layer STREQUAL "harness")
    file(GLOB_RECURSE sources ${SOURCE_DIR}/harness/*.h ${SOURCE_DIR}/harness/*.cpp)
  else()
    file(GLOB_RECURSE sources ${SOURCE_DIR}/solvers/${layer}/*.h ${SOURCE_DIR}/solvers/${layer}/*.cpp)
  endif()
  foreach(source IN LISTS sources)
    set(allowed ${allowed_${layer}})
    if(source MATCHES "/drivers/")
      list(APPEND allowed view harness)
    endif()
    file(STRINGS ${source} includes REGEX "^#include \"[a-z]+/")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^#include \"([a-z]+)/.*" "\\1" target "${line}")
      if(NOT target IN_LIST allowed)
        file(RELATIVE_PATH rel ${SOURCE_DIR} ${source})
        list(APPEND violations "${rel}: ${line} (layer ${layer} may include: ${allowed})")
      endif()
    endforeach()
  endforeach()
endforeach()
if(violations)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "layering violations:\n  ${text}")
endif()
message(STATUS "layers respected")
