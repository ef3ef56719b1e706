# Speed drivers (built in Release only; the sanitizer tree skips benchmarks/).
add_executable(trainer_benchmark trainer_benchmark.cpp)
target_link_libraries(trainer_benchmark PRIVATE zdepth_core)
set_target_properties(trainer_benchmark PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/benchmarks)

find_package(benchmark REQUIRED)
add_executable(conv_benchmark conv_benchmark.cpp)
target_link_libraries(conv_benchmark PRIVATE zdepth_core benchmark::benchmark)
set_target_properties(conv_benchmark PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/benchmarks)
