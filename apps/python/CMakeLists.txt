# The Python module `t3tune` (pybind11): a front end like the CLI, over the same library.
# Built into <build>/python (PYTHONPATH=<build>/python imports it from the build tree); `cmake --install` puts it
# in the prefix's site-packages as the configured interpreter lays it out (Debian: lib/python3.X/dist-packages,
# which /usr/bin/python3 searches for the prefix /usr/local).
file(GLOB T3TUNE_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(t3tune_python ${T3TUNE_PYTHON_SOURCES})
set_target_properties(t3tune_python PROPERTIES OUTPUT_NAME t3tune
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_compile_options(t3tune_python PRIVATE ${T3TUNE_WARNINGS})
target_link_libraries(t3tune_python PRIVATE t3tune_workflows yaml-cpp)
# The stub next to the module: editors complete the API from it (PEP 561 stub for a single-file module).
add_custom_command(TARGET t3tune_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/t3tune.pyi ${PROJECT_BINARY_DIR}/python/t3tune.pyi
  VERBATIM)

# site-packages relative to the prefix, from the interpreter itself (e.g. lib/python3.11/dist-packages).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import os, sysconfig; print(os.path.relpath(sysconfig.get_path('platlib'), sysconfig.get_paths()['data']))"
  OUTPUT_VARIABLE T3TUNE_PYTHON_SITE_DEFAULT OUTPUT_STRIP_TRAILING_WHITESPACE)
set(T3TUNE_PYTHON_INSTALL_DIR ${T3TUNE_PYTHON_SITE_DEFAULT} CACHE STRING
  "Where `cmake --install` puts the Python module, relative to the prefix")
install(TARGETS t3tune_python LIBRARY DESTINATION ${T3TUNE_PYTHON_INSTALL_DIR})
install(FILES t3tune.pyi DESTINATION ${T3TUNE_PYTHON_INSTALL_DIR})

if(T3TUNE_BUILD_TESTS)
  # tests/python (pytest) against the built module and program; bench/ and examples/ scripts on small inputs.
  set(T3TUNE_PYTHON_TEST_ENV "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "T3TUNE_BINARY=$<TARGET_FILE:t3tune_app>"
    "T3TUNE_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1")
  set(T3TUNE_PYTHON_PRELOAD "")
  if(T3TUNE_SANITIZE)
    # The interpreter is not instrumented: the ASan runtime must be loaded before anything else, so the
    # instrumented module can be imported (docs/reliability.md). libstdc++ right after it: the interpreter
    # does not link it, and ASan resolves the real __cxa_throw when it starts; without it the module's first
    # C++ exception aborts the interpreter (ASan "CHECK failed: ... real___cxa_throw != 0").
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
      OUTPUT_VARIABLE T3TUNE_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
      OUTPUT_VARIABLE T3TUNE_STDCXX_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(T3TUNE_PYTHON_PRELOAD "${T3TUNE_ASAN_RUNTIME}:${T3TUNE_STDCXX_RUNTIME}")
    list(APPEND T3TUNE_PYTHON_TEST_ENV "LD_PRELOAD=${T3TUNE_PYTHON_PRELOAD}")
  endif()
  add_test(NAME python_bindings
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  add_test(NAME python_example_log_to_gains
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/log_to_gains.py
            --out ${PROJECT_BINARY_DIR}/python_example --max-evaluations 6 --t-final 2
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  add_test(NAME python_numpy_reference
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/python_evaluate_bench.py --check-only
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(python_bindings python_example_log_to_gains python_numpy_reference PROPERTIES
    ENVIRONMENT "${T3TUNE_PYTHON_TEST_ENV}" TIMEOUT 900)
  add_test(NAME python_install
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_work
            -DSITE_DIR=${T3TUNE_PYTHON_INSTALL_DIR} -DPYTHON=${Python3_EXECUTABLE} -DPRELOAD=${T3TUNE_PYTHON_PRELOAD}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/install_check.cmake)
  set_tests_properties(python_install PROPERTIES TIMEOUT 300)
  add_dependencies(t3tune_python t3tune_app)
endif()
