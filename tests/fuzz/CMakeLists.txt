# Reader fuzz harnesses (docs/reliability.md#fuzzing), one <reader>_fuzz.cpp per file kind the program reads,
# each with its seed corpus in corpus/<reader>/.
#   default build:     <reader>_fuzz_replay, feeding every corpus file to the harness; ctest fuzz_replay_<reader>
#   -DT3TUNE_FUZZ=ON:  <reader>_fuzz, a libFuzzer program (Clang, ASan + UBSan; preset `fuzz`, .ci/fuzz)
set(T3TUNE_FUZZ_READERS model_json log_csv points_csv sim_config tuning_spec parameter_file tuned_file checkpoint)
set(T3TUNE_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

add_library(t3tune_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(t3tune_fuzz_support PUBLIC t3tune)
target_compile_options(t3tune_fuzz_support PRIVATE ${T3TUNE_WARNINGS})
if(T3TUNE_FUZZ)
  add_custom_target(t3tune_fuzzers)
endif()
foreach(reader ${T3TUNE_FUZZ_READERS})
  if(T3TUNE_FUZZ)
    set(target ${reader}_fuzz)
    add_executable(${target} ${reader}_fuzz.cpp)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(t3tune_fuzzers ${target})
  else()
    set(target ${reader}_fuzz_replay)
    add_executable(${target} ${reader}_fuzz.cpp replay_main.cpp)
    add_test(NAME fuzz_replay_${reader} COMMAND ${target} ${T3TUNE_FUZZ_CORPUS}/${reader})
    set_tests_properties(fuzz_replay_${reader} PROPERTIES TIMEOUT 120)
  endif()
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  target_compile_options(${target} PRIVATE ${T3TUNE_WARNINGS})
  target_compile_definitions(${target} PRIVATE
    T3TUNE_FUZZ_CONFIG_DIR="${PROJECT_SOURCE_DIR}/tests/data/configs"
    T3TUNE_FUZZ_SPEC_DIR="${PROJECT_SOURCE_DIR}/tests/data/specs")
  target_link_libraries(${target} PRIVATE t3tune_fuzz_support)
endforeach()
