# Native threads over core's split fills (no threads in the WASM build, which never adds this folder).
find_package(Threads REQUIRED)
add_library(gapfill_parallel STATIC parallel_fill.cc)
target_include_directories(gapfill_parallel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gapfill_parallel PUBLIC gapfill_core PRIVATE Threads::Threads)
target_compile_options(gapfill_parallel PRIVATE -Wall -Wextra)
