# One ctest per shipped experiment: recompute its quick-scale cases (--force: the case id
# does not change with the code, so complete cases from an earlier build would be stale)
# and compare them with golden/. Label `golden`; the slow experiments also carry `slow`.
file(GLOB LUMIFLOW_SPECS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/experiments/*/*.json)
foreach(spec IN LISTS LUMIFLOW_SPECS)
  get_filename_component(family_dir ${spec} DIRECTORY)
  get_filename_component(family ${family_dir} NAME)
  if(family STREQUAL "schema" OR family STREQUAL "scenes")
    continue()
  endif()
  get_filename_component(name ${spec} NAME_WE)
  add_test(NAME golden.${family}.${name}
    COMMAND lumiflow golden check ${spec} --out ${CMAKE_BINARY_DIR}/golden-results --force --quiet
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_property(GLOBAL APPEND PROPERTY LUMIFLOW_GOLDEN_TESTS golden.${family}.${name})
  file(READ ${spec} spec_text)
  if(spec_text MATCHES "\"slow\"[ \t\r\n]*:[ \t\r\n]*true")
    set_tests_properties(golden.${family}.${name} PROPERTIES LABELS "golden;slow")
  else()
    set_tests_properties(golden.${family}.${name} PROPERTIES LABELS "golden")
  endif()
endforeach()
