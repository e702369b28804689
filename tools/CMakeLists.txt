# Code version recorded in results (results must be traceable to the code that made them):
# regenerated at every build, not only at configure time.
set(code_version_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/code_version.cpp)
add_custom_target(sortlast_code_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${code_version_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/code_version.cmake
  BYPRODUCTS ${code_version_cpp}
  COMMENT "Code version from git describe" VERBATIM)

# Scenario files, scene rendering with its cache, work traces and case documents: everything a
# case needs that is not the engine (no SimGrid: the MPI backend links this, not sortlast_app).
add_library(sortlast_io STATIC
  app/atomic_file.cpp
  app/case_setup.cpp
  app/checked_file.cpp
  app/png_writer.cpp
  app/scenario.cpp
  app/scene.cpp
  app/trace_io.cpp
  ${code_version_cpp}
)
add_dependencies(sortlast_io sortlast_code_version)
target_include_directories(sortlast_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sortlast_io PRIVATE SORTLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sortlast_io PUBLIC sortlast_kernels sortlast_model tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json PNG::PNG fmt::fmt ZLIB::ZLIB)

# The commands' engines: simulated cases, fork pools, sweeps, accuracy, calibration.
add_library(sortlast_app STATIC
  app/accuracy.cpp
  app/calibration_fit.cpp
  app/case_runner.cpp
  app/engine_cells.cpp
  app/fork_pool.cpp
  app/identifiability.cpp
  app/least_squares.cpp
  app/process_pool.cpp
  app/reference_table.cpp
  app/scenario_run.cpp
  app/sweep_file.cpp
  app/sweep_run.cpp
  app/table_comparison.cpp
)
target_include_directories(sortlast_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sortlast_app PRIVATE SORTLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sortlast_app PUBLIC sortlast_io sortlast_sim Eigen3::Eigen)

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
  cli/platform_xml_command.cpp
  cli/table2_command.cpp
  cli/timeline_command.cpp
  cli/validators.cpp
)
target_compile_definitions(sortlast PRIVATE SORTLAST_VERSION="${PROJECT_VERSION}")
target_link_libraries(sortlast PRIVATE sortlast_app CLI11::CLI11 fmt::fmt)
# The contract: the program is build/sortlast.
set_target_properties(sortlast PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
