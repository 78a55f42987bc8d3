# The browser boundary, built only with Emscripten (the `wasm` preset; Ceres from tools/lib/ceres-wasm.sh).
#
# ${CMAKE_BINARY_DIR}/dist holds what a page serves:
#   gapfill_core.mjs + gapfill_core.wasm  ES module (MODULARIZE, EXPORT_ES6) for the page's module worker
#   worker.js, protocol.js                the worker (its entry when started as a module worker) and the messages
#   split_fill.js                         a fill in several workers at once (the page's side)
#   gapfill_worker_single.js              one classic, self-contained worker script for the offline page (wasm
#                                         inlined, SINGLE_FILE): new Worker(URL.createObjectURL(new Blob([text])))
# and the core's GoogleTest suite compiled to WASM, run under Node by ctest, plus the Node tests of tests/wasm.

set(GAPFILL_WASM_DIST ${CMAKE_BINARY_DIR}/dist)

# C++ try/catch must really catch in every object of a module (the boundary turns gapfill::Error into data):
# core, the bindings and googletest compile and link with -fexceptions, as Ceres does.
target_compile_options(gapfill_core PUBLIC -fexceptions)
target_link_options(gapfill_core PUBLIC -fexceptions)
add_compile_options(-fexceptions)
# emcc's JS optimiser (every link at -O1 and above) needs acorn from Debian's node modules.
set_property(DIRECTORY PROPERTY RULE_LAUNCH_LINK "${CMAKE_COMMAND} -E env NODE_PATH=/usr/share/nodejs")

add_library(gapfill_bindings OBJECT bindings.cc conversions.cc)  # registration; the value conversions
target_link_libraries(gapfill_bindings PRIVATE gapfill_core)
target_compile_definitions(gapfill_bindings PRIVATE GAPFILL_VERSION="${PROJECT_VERSION}")
target_compile_options(gapfill_bindings PRIVATE -Wall -Wextra)

# MAXIMUM_MEMORY=4GB (the wasm32 limit; the default is 2 GB): a 30-minute, 100-marker, 120 Hz trial is 518 MB of
# doubles, and the worker's session holds the loaded trial, the fill's base and its result, with the source file
# inside each (docs/results.md, Robustness).
set(gapfill_module_link --bind -O3 -sMODULARIZE=1 -sEXPORT_NAME=createGapfillCore -sALLOW_MEMORY_GROWTH=1
                        -sMAXIMUM_MEMORY=4GB -sENVIRONMENT=web,worker -sFILESYSTEM=0)
function(gapfill_wasm_module name suffix)
  add_executable(${name} $<TARGET_OBJECTS:gapfill_bindings>)
  set_target_properties(${name} PROPERTIES SUFFIX ${suffix} RUNTIME_OUTPUT_DIRECTORY ${GAPFILL_WASM_DIST})
  target_link_libraries(${name} PRIVATE gapfill_core)
  target_link_options(${name} PRIVATE ${gapfill_module_link} ${ARGN})
endfunction()
gapfill_wasm_module(gapfill_core_module ".mjs" -sEXPORT_ES6=1)
set_target_properties(gapfill_core_module PROPERTIES OUTPUT_NAME gapfill_core)
gapfill_wasm_module(gapfill_core_single ".js" -sSINGLE_FILE=1)

# The worker's JS next to the module it imports, and the offline worker assembled from the same files.
# split_fill.js is for the page's side (it drives several workers); it is copied beside them for other pages.
set(worker_sources ${CMAKE_CURRENT_SOURCE_DIR}/protocol.js ${CMAKE_CURRENT_SOURCE_DIR}/worker.js)
add_custom_command(
  OUTPUT ${GAPFILL_WASM_DIST}/protocol.js ${GAPFILL_WASM_DIST}/worker.js ${GAPFILL_WASM_DIST}/split_fill.js
         ${GAPFILL_WASM_DIST}/gapfill_worker_single.js
  COMMAND ${CMAKE_COMMAND} -E copy ${worker_sources} ${CMAKE_CURRENT_SOURCE_DIR}/split_fill.js ${GAPFILL_WASM_DIST}
  COMMAND ${CMAKE_COMMAND} -DCORE=$<TARGET_FILE:gapfill_core_single> -DPROTOCOL=${CMAKE_CURRENT_SOURCE_DIR}/protocol.js
          -DWORKER=${CMAKE_CURRENT_SOURCE_DIR}/worker.js -DOUT=${GAPFILL_WASM_DIST}/gapfill_worker_single.js
          -P ${CMAKE_CURRENT_SOURCE_DIR}/single_worker.cmake
  DEPENDS ${worker_sources} ${CMAKE_CURRENT_SOURCE_DIR}/split_fill.js gapfill_core_single
          ${CMAKE_CURRENT_SOURCE_DIR}/single_worker.cmake
  COMMENT "wasm: worker scripts in ${GAPFILL_WASM_DIST}")
add_custom_target(gapfill_worker_scripts ALL DEPENDS ${GAPFILL_WASM_DIST}/gapfill_worker_single.js)

if(NOT GAPFILL_BUILD_TESTS)
  return()
endif()
enable_testing()  # the top level enables testing only after this directory

# The core's GoogleTest suite as one WASM binary under Node (-O2: it is built on every CI run, and compile time
# matters more than speed). NODERAWFS gives it the real file system, so ../shared/data paths work as natively.
set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
target_compile_options(gtest PRIVATE -O1)
target_compile_options(gtest_main PRIVATE -O1)
file(GLOB gapfill_core_tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/core/*_test.cc)
file(GLOB gapfill_test_support CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/support/*.cc)
# The synthetic walker (tools/synth) is portable core-only code that the tests use in-process.
add_executable(core_tests_wasm ${gapfill_core_tests} ${gapfill_test_support} ${CMAKE_SOURCE_DIR}/tools/synth/walker.cc)
target_include_directories(core_tests_wasm PRIVATE ${CMAKE_SOURCE_DIR}/tests/support ${CMAKE_SOURCE_DIR}/core/src
                                                   ${CMAKE_SOURCE_DIR}/tools/synth)
target_link_libraries(core_tests_wasm PRIVATE gapfill_core Ceres::ceres gtest gtest_main)  # frame_problem_test compares with ceres::Solve
target_compile_definitions(core_tests_wasm PRIVATE GAPFILL_SHARED_DATA="${GAPFILL_SHARED_DATA}")
target_compile_options(core_tests_wasm PRIVATE -O2)
target_link_options(core_tests_wasm PRIVATE -O2 -sALLOW_MEMORY_GROWTH=1 -sENVIRONMENT=node -sNODERAWFS=1
                    -sEXIT_RUNTIME=1 --pre-js ${CMAKE_CURRENT_SOURCE_DIR}/node_env.js)
set_property(TARGET core_tests_wasm APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/node_env.js)
include(GoogleTest)
gtest_discover_tests(core_tests_wasm TEST_PREFIX wasm. DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)

# The Node tests of the shipped module and worker (tests/wasm). tools/lib/test-wasm.sh runs them directly to
# count them one by one; here they are one ctest so that `ctest --preset wasm` runs everything.
file(GLOB gapfill_node_tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/wasm/*.test.mjs)
add_test(NAME wasm.node COMMAND node --test ${gapfill_node_tests})
set_tests_properties(wasm.node PROPERTIES
  ENVIRONMENT "GAPFILL_WASM_DIST=${GAPFILL_WASM_DIST};GAPFILL_SHARED_DATA=${GAPFILL_SHARED_DATA}"
  TIMEOUT 600)
