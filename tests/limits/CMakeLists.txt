# Memory limits of the readers: a separate executable because it replaces the global operator new and
# delete to measure the peak of live heap bytes while a reader runs (under ASan too: the replacement allocates
# with malloc, which ASan still checks).
add_executable(limits_tests alloc_limits_test.cc ${CMAKE_CURRENT_SOURCE_DIR}/../support/test_data.cc)
target_include_directories(limits_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support ${CMAKE_SOURCE_DIR}/core/src)
target_link_libraries(limits_tests PRIVATE gapfill_core GTest::gtest GTest::gtest_main)
target_compile_definitions(limits_tests PRIVATE GAPFILL_SHARED_DATA="${GAPFILL_SHARED_DATA}"
                                                GAPFILL_MALFORMED_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/corpus")
gtest_discover_tests(limits_tests TEST_PREFIX limits. DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Data safety through read → fill → write → read over the shared recordings, the malformed corpus and generated
# walkers (an ordinary GoogleTest executable; here because it shares the corpus path with the limits).
add_executable(safety_tests data_safety_test.cc ${CMAKE_CURRENT_SOURCE_DIR}/../support/test_data.cc)
target_include_directories(safety_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support ${CMAKE_SOURCE_DIR}/core/src)
target_link_libraries(safety_tests PRIVATE gapfill_core gapfill_synth GTest::gtest GTest::gtest_main)
target_compile_definitions(safety_tests PRIVATE GAPFILL_SHARED_DATA="${GAPFILL_SHARED_DATA}"
                                                GAPFILL_MALFORMED_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/../fuzz/corpus")
gtest_discover_tests(safety_tests TEST_PREFIX safety. DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
