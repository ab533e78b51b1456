# Small programs, one workflow each (docs/deploy.md).
#
# closed_loop_example: `t3tune export` writes the case-study controller as C at build time; the program compiles
# that file as strict C99 (-std=c99 -pedantic -Wall -Wextra -Werror, as a deployment would) and runs it in closed
# loop against the simulator's plant, beside the library's own rollout of the same parameter file.
set(T3TUNE_EXAMPLE_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${T3TUNE_EXAMPLE_GENERATED}/case_study.c ${T3TUNE_EXAMPLE_GENERATED}/case_study.h
         ${T3TUNE_EXAMPLE_GENERATED}/case_study_params.json
  COMMAND t3tune_app export --preset default --out ${T3TUNE_EXAMPLE_GENERATED} --name case_study
  DEPENDS t3tune_app
  COMMENT "t3tune export: the case-study controller as C99"
  VERBATIM)
add_executable(closed_loop_example closed_loop_example.cpp ${T3TUNE_EXAMPLE_GENERATED}/case_study.c)
set_source_files_properties(${T3TUNE_EXAMPLE_GENERATED}/case_study.c PROPERTIES
  COMPILE_OPTIONS "-pedantic;-Wall;-Wextra;-Werror")
set_target_properties(closed_loop_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
target_include_directories(closed_loop_example PRIVATE ${T3TUNE_EXAMPLE_GENERATED})
target_compile_options(closed_loop_example PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${T3TUNE_WARNINGS}>)
target_compile_definitions(closed_loop_example PRIVATE
  T3TUNE_EXAMPLE_PARAMS="${T3TUNE_EXAMPLE_GENERATED}/case_study_params.json")
target_link_libraries(closed_loop_example PRIVATE t3tune m)

# custom_parts_example: one's own plant, path, controller and cost term through the library's interfaces
# (docs/library.md); linked against the library alone, as an installed consumer would.
add_executable(custom_parts_example custom_parts_example.cpp)
set_target_properties(custom_parts_example PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
target_compile_options(custom_parts_example PRIVATE ${T3TUNE_WARNINGS})
target_link_libraries(custom_parts_example PRIVATE t3tune)
if(T3TUNE_BUILD_TESTS)
  add_test(NAME custom_parts_example COMMAND custom_parts_example)
  add_test(NAME closed_loop_example COMMAND closed_loop_example)
endif()
