# The portable library: no Emscripten, no file paths, no globals, no printing.
file(GLOB GAPFILL_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/fill/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/fill/gomes2021/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/fill/comparators/*.cc)
add_library(gapfill_core STATIC ${GAPFILL_CORE_SOURCES})
target_include_directories(gapfill_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gapfill_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE Ceres::ceres)
target_compile_options(gapfill_core PRIVATE -Wall -Wextra)
