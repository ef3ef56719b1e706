find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per tests/*_test.cpp; every TEST becomes a CTest entry.
file(GLOB ZDEPTH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(NOT ZDEPTH_MPI)  # the mpirun tests need an MPI build
  list(FILTER ZDEPTH_TEST_SOURCES EXCLUDE REGEX "distributed_training_test\\.cpp$")
endif()
foreach(source ${ZDEPTH_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE zdepth_costs GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ZDEPTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # ctest -j runs one test per core, so each test gets one OpenMP thread unless it sets its
  # own count (the thread-count determinism tests do). With the OpenMP default (all cores)
  # per test, the two cores were oversubscribed and libgomp's spin-waiting made the learning
  # tests ~10x slower on a 2-core machine (591 s against 57 s for TrainerLearning.EveryTerm*).
  # The kernels by the fixed rules (ZDEPTH_CONV_KERNELS=rules, src/nn/conv_kernel_choice.h) and
  # no kernel cache: a test's float results do not depend on timings or on another test's
  # choices (conv_kernel_choice_test sets the measured policy itself).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120
                       PROPERTIES TIMEOUT 1800
                       ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE;ZDEPTH_CONV_KERNELS=rules;ZDEPTH_KERNEL_CACHE=none")
endforeach()

# The study report's library, and the report program its fixture test runs.
target_link_libraries(study_statistics_test PRIVATE zdepth_study)
add_dependencies(study_report_test study_report)
target_compile_definitions(study_report_test PRIVATE ZDEPTH_BINARY_DIR="${CMAKE_BINARY_DIR}")

# compare_runs, which its fixture test runs.
target_link_libraries(compare_runs_test PRIVATE zdepth_study)
add_dependencies(compare_runs_test compare_runs)
target_compile_definitions(compare_runs_test PRIVATE ZDEPTH_BINARY_DIR="${CMAKE_BINARY_DIR}")

# The bf16 comparison program its fixture test runs.
add_dependencies(bf16_compare_test bf16_compare)
target_compile_definitions(bf16_compare_test PRIVATE ZDEPTH_BINARY_DIR="${CMAKE_BINARY_DIR}")

# Tests that run the programs need them built, and where they are.
add_dependencies(training_end_to_end_test train predict)
target_compile_definitions(training_end_to_end_test PRIVATE ZDEPTH_BINARY_DIR="${CMAKE_BINARY_DIR}")
if(ZDEPTH_MPI)
  add_dependencies(distributed_training_test train predict)
  target_compile_definitions(distributed_training_test PRIVATE ZDEPTH_BINARY_DIR="${CMAKE_BINARY_DIR}"
                             ZDEPTH_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

# The PyTorch twin against these programs (python/tests, issue 27): Debian's python3 with
# python3-torch, -numpy, -opencv, -onnx and -pytest (scripts/setup.sh). /usr/bin first, so
# that another python3 on PATH (a pyenv without Debian's packages) is not taken. Release
# only: the sanitizer tree's programs are the same code, ~10x slower.
if(NOT ZDEPTH_SANITIZE)
  find_program(ZDEPTH_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  find_program(ZDEPTH_PYTHON3 NAMES python3)
  if(ZDEPTH_PYTHON3)
    add_test(NAME python_twin
             COMMAND ${ZDEPTH_PYTHON3} -m pytest ${PROJECT_SOURCE_DIR}/python/tests -q -p no:cacheprovider)
    set_tests_properties(python_twin PROPERTIES TIMEOUT 1800
                         ENVIRONMENT "ZDEPTH_BINARY_DIR=${CMAKE_BINARY_DIR};OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE;ZDEPTH_CONV_KERNELS=rules;ZDEPTH_KERNEL_CACHE=none")
  else()
    # A test that fails, not one that is missing: setup.sh installs python3.
    add_test(NAME python_twin COMMAND sh -c "echo 'python_twin: no python3 found: run scripts/setup.sh' >&2; exit 1")
  endif()
endif()
