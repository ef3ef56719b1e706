find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per tests/*_test.cpp; every TEST becomes a CTest entry.
file(GLOB ZDEPTH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${ZDEPTH_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE zdepth_costs GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ZDEPTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 1800)
endforeach()

# Tests that run the programs need them built, and where they are.
add_dependencies(training_end_to_end_test train predict)
target_compile_definitions(training_end_to_end_test PRIVATE ZDEPTH_BINARY_DIR="${CMAKE_BINARY_DIR}")
