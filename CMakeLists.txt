cmake_minimum_required(VERSION 3.16)
project(gapfill VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Native and WASM must compute the same bits: no fused multiply-add contraction anywhere.
add_compile_options(-ffp-contract=off)

option(GAPFILL_BUILD_TESTS "Build the test suites" ON)
option(GAPFILL_BUILD_TOOLS "Build the CLI, generators and benchmarks (native only)" ON)
option(GAPFILL_FUZZ "Build the libFuzzer targets only (clang; the fuzz preset)" OFF)

# Pinned to what Debian 12 ships: Eigen 3.4.0, Ceres 2.1.0 (the WASM build compiles the same Ceres source).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
# nlohmann/json 3.11 (Debian's nlohmann-json3-dev, header-only), through its CMake package natively. Its package
# points at /usr/include, which Emscripten must not search (glibc's headers would shadow its own libc), so the WASM
# build sees only the nlohmann folder, through a link in the build tree.
if(EMSCRIPTEN)
  find_path(GAPFILL_NLOHMANN_JSON_INCLUDE nlohmann/json.hpp PATHS /usr/include NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
  if(NOT GAPFILL_NLOHMANN_JSON_INCLUDE)
    message(FATAL_ERROR "nlohmann/json.hpp not found: install Debian's nlohmann-json3-dev")
  endif()
  set(GAPFILL_JSON_ONLY ${CMAKE_BINARY_DIR}/nlohmann-json-include)
  file(MAKE_DIRECTORY ${GAPFILL_JSON_ONLY})
  file(CREATE_LINK ${GAPFILL_NLOHMANN_JSON_INCLUDE}/nlohmann ${GAPFILL_JSON_ONLY}/nlohmann SYMBOLIC)
  add_library(gapfill_nlohmann_json INTERFACE)
  target_include_directories(gapfill_nlohmann_json SYSTEM INTERFACE ${GAPFILL_JSON_ONLY})
  add_library(nlohmann_json::nlohmann_json ALIAS gapfill_nlohmann_json)
else()
  find_package(nlohmann_json 3.11 REQUIRED)
endif()

# Where the shared recordings live; tests skip (and say so) when the folder is absent.
set(GAPFILL_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared test recordings")

add_subdirectory(core)
if(EMSCRIPTEN)
  add_subdirectory(wasm)
elseif(GAPFILL_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(GAPFILL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
