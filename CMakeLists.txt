cmake_minimum_required(VERSION 3.18)
project(t3tune VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
find_program(T3TUNE_CCACHE ccache)
if(T3TUNE_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${T3TUNE_CCACHE})
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(T3TUNE_WITH_OPENMP "Parallel rollouts with OpenMP" ON)
# Scenario ensembles spread over MPI ranks (docs/distributed.md); on when an MPI library (Debian's Open MPI) is
# found. Without it everything builds and runs on one process as before.
# The C API through the CXX component (no C language needed here or in consumers), without the C++ bindings.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
option(T3TUNE_WITH_MPI "Rollouts spread over MPI ranks under mpirun" ${MPI_CXX_FOUND})
option(T3TUNE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(T3TUNE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# The Python module (apps/python): needs Debian's python3-dev and pybind11-dev. Debian's interpreter by default,
# not whatever `python3` comes first on PATH (a pyenv build has other headers and another site-packages).
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for")
find_package(Python3 COMPONENTS Interpreter Development QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(T3TUNE_PYTHON_DEFAULT ON)
else()
  set(T3TUNE_PYTHON_DEFAULT OFF)
endif()
option(T3TUNE_BUILD_PYTHON "Build the Python module (pybind11)" ${T3TUNE_PYTHON_DEFAULT})
option(T3TUNE_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer (docs/reliability.md)" OFF)
# libFuzzer harnesses of the readers (tests/fuzz, docs/reliability.md#fuzzing): Clang only; the library is
# built with coverage instrumentation + ASan + UBSan. Without it the harnesses are plain corpus-replay tests.
option(T3TUNE_FUZZ "Build the reader fuzzers (libFuzzer; needs Clang; preset 'fuzz')" OFF)


find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SUNDIALS REQUIRED COMPONENTS cvode nvecserial)
find_package(muparser REQUIRED)
find_package(Boost 1.71 REQUIRED)  # header-only Boost.Math (Student t quantiles of the Table 2 workflow)
if(T3TUNE_WITH_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()
if(T3TUNE_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

set(T3TUNE_WARNINGS -Wall -Wextra)

# The library: every .cpp under src/.
file(GLOB_RECURSE T3TUNE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
if(T3TUNE_FUZZ)
  # The fuzz build links only the reader harnesses: the identification algorithms (the slowest sources to
  # compile, and no reader calls them) are left out; its log reader stays.
  list(FILTER T3TUNE_SOURCES EXCLUDE REGEX "/src/ident/")
  list(APPEND T3TUNE_SOURCES ${PROJECT_SOURCE_DIR}/src/ident/ident_log.cpp)
endif()
add_library(t3tune ${T3TUNE_SOURCES})
add_library(t3tune::t3tune ALIAS t3tune)
target_include_directories(t3tune PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_options(t3tune PRIVATE ${T3TUNE_WARNINGS})
if(T3TUNE_SANITIZE)
  # PUBLIC: everything linking the library (program, tests, examples, an installed consumer) is instrumented
  # too. A finding aborts the process, so a test that triggers one fails instead of printing a report.
  set(T3TUNE_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(t3tune PUBLIC ${T3TUNE_SANITIZER_FLAGS})
  target_link_options(t3tune PUBLIC ${T3TUNE_SANITIZER_FLAGS})
  # Under ASan Eigen stops assuming malloc is 16-byte aligned and allocates with its own offset header, while
  # the uninstrumented libceres allocates with plain malloc: an Eigen matrix made in libceres and freed in our
  # inlined code (ceres::GradientChecker) is a false heap-buffer-overflow. Malloc is 16-byte aligned on x86-64
  # glibc and under ASan (Eigen asserts it in this build). Defined for every file, not one: Eigen's
  # aligned_malloc is an inline function, and two definitions of it in one program would be an ODR violation.
  target_compile_definitions(t3tune PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(T3TUNE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "T3TUNE_FUZZ needs Clang (cmake --preset fuzz), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # Coverage feedback for libFuzzer in the library; the fuzzer's main is linked into each harness only.
  set(T3TUNE_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(t3tune PUBLIC ${T3TUNE_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
  target_link_options(t3tune PUBLIC ${T3TUNE_FUZZ_FLAGS})
endif()
# The vectorised evaluator: with errno semantics GCC turns every sqrt into a scalar call behind a check (the
# evaluator's arguments are never negative, and nothing reads errno). Results are the same bits.
# -ffp-contract=off: the compiler fuses no multiply-add on its own (it would where a backend's instruction set
# has FMA, and differently at -O0 / -Og), so every backend and build type rounds the same operations: the
# fused ones are explicit (src/fuzzy/poly_math.hpp). docs/evaluator.md#backends.
set_source_files_properties(src/fuzzy/fls_evaluator.cpp src/fuzzy/batch_math.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
if(T3TUNE_FUZZ)
  # Clang 14 has no __builtin_cpu_supports("x86-64-v3"/"x86-64-v4"): the fuzz build compiles only the portable
  # evaluator (the #else branches). The backend table (evaluator_backend.cpp) takes the same branch, so it
  # offers the portable backend only ("auto" = portable) and refuses avx2 / avx512 instead of naming a kernel
  # that is not compiled.
  set_property(SOURCE src/fuzzy/fls_evaluator.cpp src/fuzzy/batch_math.cpp src/fuzzy/evaluator_backend.cpp
    APPEND PROPERTY COMPILE_OPTIONS -U__ELF__)
endif()
target_compile_definitions(t3tune PUBLIC T3TUNE_VERSION="${PROJECT_VERSION}")
target_link_libraries(t3tune PUBLIC Eigen3::Eigen Ceres::ceres nlohmann_json::nlohmann_json
  PRIVATE NLopt::nlopt SUNDIALS::cvode SUNDIALS::nvecserial muparser::muparser)
# yaml-cpp is public: io/yaml_node.hpp (the checked reader plant and reference factories use) includes it.
target_link_libraries(t3tune PUBLIC yaml-cpp)
if(T3TUNE_WITH_OPENMP)
  target_link_libraries(t3tune PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(t3tune PUBLIC T3TUNE_WITH_OPENMP=1)
endif()
if(T3TUNE_WITH_MPI)
  # Only the executor sources see MPI (its headers, T3TUNE_WITH_MPI); the public headers do not depend on it.
  target_link_libraries(t3tune PRIVATE $<LINK_ONLY:MPI::MPI_CXX>)
  set_source_files_properties(src/tune/mpi_executor.cpp src/tune/scenario_executor.cpp PROPERTIES
    INCLUDE_DIRECTORIES "${MPI_CXX_INCLUDE_DIRS}"
    COMPILE_DEFINITIONS "T3TUNE_WITH_MPI=1;OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1")  # the C API only
  set(T3TUNE_FIND_MPI "set(MPI_CXX_SKIP_MPICXX ON)\nfind_dependency(MPI COMPONENTS CXX)")
endif()

# The program's workflows (main job, Table 2 experiment, plots): part of the program, not of the library.
# T3TUNE_SOURCE_DIR locates the committed datasets and specs for the program's defaults; it never reaches
# the installed library or its exported target.
file(GLOB T3TUNE_WORKFLOW_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/t3tune/workflows/*.cpp)
add_library(t3tune_workflows STATIC ${T3TUNE_WORKFLOW_SOURCES})
target_include_directories(t3tune_workflows PUBLIC ${PROJECT_SOURCE_DIR}/apps/t3tune)
target_compile_options(t3tune_workflows PRIVATE ${T3TUNE_WARNINGS})
target_compile_definitions(t3tune_workflows PUBLIC T3TUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(t3tune_workflows PUBLIC t3tune PRIVATE Boost::headers)

# The program.
file(GLOB T3TUNE_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/t3tune/*.cpp)
add_executable(t3tune_app ${T3TUNE_APP_SOURCES})
set_target_properties(t3tune_app PROPERTIES OUTPUT_NAME t3tune RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_options(t3tune_app PRIVATE ${T3TUNE_WARNINGS})
target_link_libraries(t3tune_app PRIVATE t3tune_workflows CLI11::CLI11)

install(TARGETS t3tune EXPORT t3tuneTargets ARCHIVE DESTINATION lib LIBRARY DESTINATION lib)
install(TARGETS t3tune_app RUNTIME DESTINATION bin)
install(DIRECTORY include/ DESTINATION include)
install(EXPORT t3tuneTargets NAMESPACE t3tune:: DESTINATION lib/cmake/t3tune)
# Package config: consumers call find_package(t3tune) and link t3tune::t3tune.
file(WRITE ${PROJECT_BINARY_DIR}/t3tuneConfig.cmake.in [=[
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.3 NO_MODULE)
find_dependency(Ceres)
find_dependency(nlohmann_json 3)
find_dependency(NLopt)
find_dependency(yaml-cpp)
find_dependency(muparser)
find_dependency(SUNDIALS COMPONENTS cvode nvecserial)
find_dependency(OpenMP COMPONENTS CXX)
@T3TUNE_FIND_MPI@
include("${CMAKE_CURRENT_LIST_DIR}/t3tuneTargets.cmake")
]=])
configure_file(${PROJECT_BINARY_DIR}/t3tuneConfig.cmake.in ${PROJECT_BINARY_DIR}/t3tuneConfig.cmake @ONLY)
include(CMakePackageConfigHelpers)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/t3tuneConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/t3tuneConfig.cmake ${PROJECT_BINARY_DIR}/t3tuneConfigVersion.cmake
  DESTINATION lib/cmake/t3tune)

if(T3TUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(T3TUNE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(T3TUNE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(examples)
if(T3TUNE_BUILD_PYTHON)
  add_subdirectory(apps/python)
endif()
