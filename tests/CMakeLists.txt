# The reader fuzz harnesses: corpus-replay tests here, libFuzzer programs with T3TUNE_FUZZ.
add_subdirectory(fuzz)
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB T3TUNE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(t3tune_tests ${T3TUNE_TEST_SOURCES})
target_compile_options(t3tune_tests PRIVATE ${T3TUNE_WARNINGS})
target_link_libraries(t3tune_tests PRIVATE t3tune_workflows GTest::gtest GTest::gtest_main)
target_compile_definitions(t3tune_tests PRIVATE
  T3TUNE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  T3TUNE_BINARY="$<TARGET_FILE:t3tune_app>")
add_dependencies(t3tune_tests t3tune_app)
if(T3TUNE_WITH_MPI AND MPIEXEC_EXECUTABLE)
  # The MPI tests (mpi_*_test.cpp) start the program under this mpirun; without it they are skipped.
  target_compile_definitions(t3tune_tests PRIVATE T3TUNE_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
gtest_discover_tests(t3tune_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The exported package works for a consumer: install into a scratch prefix, build tests/install_consumer, run it.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install_consumer
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer_work -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600)

# docs/library.md's complete example, built against the installed package and run (in its own work dir).
add_test(NAME library_guide
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/library_guide -DPROGRAM=my_robot
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/library_guide_work -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.cmake)
set_tests_properties(library_guide PROPERTIES TIMEOUT 900)

# The documented numbers are asserted to their printed digits in the builds shown to reproduce their bits
# (tests/documented_build.hpp): Release and the sanitizer build. The sanitizer build's heaviest tests run a
# reduced workload (T3TUNE_INSTRUMENTED_BUILD).
if(CMAKE_BUILD_TYPE STREQUAL "Release" OR T3TUNE_SANITIZE)
  target_compile_definitions(t3tune_tests PRIVATE T3TUNE_DOCUMENTED_NUMBERS_BUILD=1)
endif()
if(T3TUNE_SANITIZE)
  target_compile_definitions(t3tune_tests PRIVATE T3TUNE_INSTRUMENTED_BUILD=1)
endif()

# The evaluator and closed-loop tests once more per evaluator backend (include/t3tune/fuzzy/evaluator_backend.hpp),
# forced through T3TUNE_EVALUATOR_BACKEND. A backend this CPU cannot run makes the binary print why and exit 77
# (tests/evaluator_backend_test.cpp): ctest reports a skip. (The cross-backend comparisons run every backend
# themselves, so they run once, in the main list.)
set(T3TUNE_BACKEND_TEST_FILTER
  "EvaluatorBackend*:Membership*:UnitPower*:BatchMath*:FlsEvaluator*:FlsModel*:EvalCommand*:ClosedLoop*:SimulateCommand*:PaperFactorial*:-EvaluatorBackend.SimulateAndTune*:EvaluatorBackend.EveryBackendGives*:EvaluatorBackend.BatchKernelsGive*")
foreach(backend portable avx2 avx512)
  add_test(NAME evaluator_backend_${backend} COMMAND t3tune_tests --gtest_filter=${T3TUNE_BACKEND_TEST_FILTER})
  set_tests_properties(evaluator_backend_${backend} PROPERTIES
    ENVIRONMENT T3TUNE_EVALUATOR_BACKEND=${backend} SKIP_RETURN_CODE 77 TIMEOUT 900)
endforeach()
