# Native GoogleTest suites (one *_test.cc per core piece). The WASM build adds its own targets in wasm/.
if(EMSCRIPTEN)
  return()
endif()
if(GAPFILL_FUZZ)  # the fuzz preset builds only the libFuzzer targets
  add_subdirectory(fuzz)
  return()
endif()
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB GAPFILL_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cc)
file(GLOB GAPFILL_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cc)
add_executable(core_tests ${GAPFILL_CORE_TESTS} ${GAPFILL_TEST_SUPPORT})
target_include_directories(core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support ${CMAKE_SOURCE_DIR}/core/src)
target_link_libraries(core_tests PRIVATE gapfill_core Ceres::ceres GTest::gtest GTest::gtest_main)  # Ceres: frame_problem_test
target_link_libraries(core_tests PRIVATE gapfill_synth)  # the synthetic walker (tools/synth), in-process
target_compile_definitions(core_tests PRIVATE GAPFILL_SHARED_DATA="${GAPFILL_SHARED_DATA}")
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_subdirectory(fuzz)
add_subdirectory(limits)  # the readers' memory limits (its own executable: it replaces operator new)

# The CLI, end to end: exit codes and messages.
if(TARGET gapfill)
  file(GLOB GAPFILL_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
  foreach(t ${GAPFILL_CLI_TESTS})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME cli.${name} COMMAND bash ${t} $<TARGET_FILE:gapfill> ${GAPFILL_SHARED_DATA})
    set_tests_properties(cli.${name} PROPERTIES SKIP_RETURN_CODE 77)  # 77: ../shared/data absent, said so
  endforeach()
endif()

# Native threads (tools/parallel): not part of core, so not of the WASM suite either.
if(TARGET gapfill_parallel)
  add_executable(parallel_tests parallel/parallel_fill_test.cc support/body_trial.cc support/synthetic.cc
                                support/test_data.cc support/same_fill.cc)
  target_include_directories(parallel_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(parallel_tests PRIVATE gapfill_parallel gapfill_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(parallel_tests PRIVATE GAPFILL_SHARED_DATA="${GAPFILL_SHARED_DATA}")
  gtest_discover_tests(parallel_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()
