find_package(benchmark REQUIRED)

# One Google Benchmark executable per benchmarks/*_benchmark.cpp, in build/benchmarks/.
file(GLOB ZDEPTH_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
foreach(source ${ZDEPTH_BENCHMARK_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE zdepth_costs benchmark::benchmark)
endforeach()
