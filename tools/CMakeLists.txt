# Native programs over core: the gapfill CLI, generators and benchmarks.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_subdirectory(parallel)  # native threads for one fill, used by the CLI and the benchmark

file(GLOB GAPFILL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(gapfill ${GAPFILL_CLI_SOURCES})
target_link_libraries(gapfill PRIVATE gapfill_core gapfill_parallel)
target_compile_definitions(gapfill PRIVATE GAPFILL_VERSION="${PROJECT_VERSION}")
target_compile_options(gapfill PRIVATE -Wall -Wextra)

# Each tool folder has its own CMakeLists.txt.
foreach(sub synth bench malformed)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
