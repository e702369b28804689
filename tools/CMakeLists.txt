# Code version recorded in results (results must be traceable to the code that made them):
# regenerated at every build, not only at configure time.
set(code_version_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/code_version.cpp)
add_custom_target(sortlast_code_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${code_version_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/code_version.cmake
  BYPRODUCTS ${code_version_cpp}
  COMMENT "Code version from git describe" VERBATIM)

# Scenario files, scene rendering with its cache, and result writers: shared by the commands.
add_library(sortlast_app STATIC
  app/accuracy.cpp
  app/atomic_file.cpp
  app/calibration_fit.cpp
  app/case_runner.cpp
  app/engine_cells.cpp
  app/fork_pool.cpp
  app/identifiability.cpp
  app/least_squares.cpp
  app/png_writer.cpp
  app/process_pool.cpp
  app/reference_table.cpp
  app/scenario.cpp
  app/scene.cpp
  app/scenario_run.cpp
  app/sweep_file.cpp
  app/sweep_run.cpp
  app/table_comparison.cpp
  app/trace_io.cpp
  ${code_version_cpp}
)
add_dependencies(sortlast_app sortlast_code_version)
target_include_directories(sortlast_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sortlast_app PRIVATE SORTLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sortlast_app PUBLIC sortlast_kernels sortlast_sim tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json PNG::PNG fmt::fmt Eigen3::Eigen)

add_executable(sortlast
  main.cpp
  cli/accuracy_command.cpp
  cli/calibrate_command.cpp
  cli/case_command.cpp
  cli/demo_command.cpp
  cli/render_command.cpp
  cli/run_command.cpp
  cli/sparsity_command.cpp
  cli/sweep_command.cpp
  cli/list_command.cpp
  cli/table2_command.cpp
  cli/timeline_command.cpp
  cli/validators.cpp
)
target_compile_definitions(sortlast PRIVATE SORTLAST_VERSION="${PROJECT_VERSION}")
target_link_libraries(sortlast PRIVATE sortlast_app CLI11::CLI11 fmt::fmt)
# The contract: the program is build/sortlast.
set_target_properties(sortlast PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
