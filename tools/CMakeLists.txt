# The program and its study layers, one library per folder; includes are rooted at the project
# ("tools/study/scenario.hpp"). From the bottom up:
#   store/      files: atomic writes, checksummed files, PNG, the code version
#   study/      what a case needs that is not the engine: scenario and reference files, the
#               scene and its cache, case set-up, work traces (no SimGrid: the MPI backend links
#               this)
#   run/        simulated cases, the process pools, scenario runs, sweep files and runs
#   calibrate/  the fit of the cost constants: least squares, identifiability, table comparison
#   accuracy/   the model ladder's accuracy report
#   sortlast/   the program: main and one file per command (commands/)

# Code version recorded in results (results must be traceable to the code that made them):
# regenerated at every build, not only at configure time.
set(code_version_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/code_version.cpp)
add_custom_target(sortlast_code_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${code_version_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/code_version.cmake
  BYPRODUCTS ${code_version_cpp}
  COMMENT "Code version from git describe" VERBATIM)

add_library(sortlast_store STATIC
  store/atomic_file.cpp
  store/checked_file.cpp
  store/png_writer.cpp
  ${code_version_cpp}
)
add_dependencies(sortlast_store sortlast_code_version)
target_include_directories(sortlast_store PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sortlast_store PUBLIC sortlast_compositing fmt::fmt PRIVATE PNG::PNG
                      ZLIB::ZLIB)

add_library(sortlast_study STATIC
  study/case_setup.cpp study/case_result.cpp
  study/progress_line.cpp
  study/chrome_trace.cpp
  study/reference_table.cpp
  study/expectations.cpp
  study/scenario.cpp
  study/scene.cpp
  study/trace_io.cpp
)
target_compile_definitions(sortlast_study PRIVATE SORTLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sortlast_study PUBLIC sortlast_store sortlast_kernels sortlast_model
                      tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)

add_library(sortlast_run STATIC
  run/case_runner.cpp
  run/engine_cells.cpp
  run/process_pool_fork.cpp
  run/process_pool_exec.cpp
  run/scenario_run.cpp
  run/sweep_file.cpp
  run/sweep_run.cpp
  run/sweep_summary.cpp
  run/xml_probe.cpp
)
target_link_libraries(sortlast_run PUBLIC sortlast_study sortlast_sim sortlast_analytic)

add_library(sortlast_calibrate STATIC
  calibrate/calibration_fit.cpp
  calibrate/host_calibration.cpp
  calibrate/identifiability.cpp
  calibrate/least_squares.cpp
  calibrate/table_comparison.cpp
)
target_link_libraries(sortlast_calibrate PUBLIC sortlast_run Eigen3::Eigen)

add_library(sortlast_accuracy STATIC accuracy/accuracy.cpp)
target_link_libraries(sortlast_accuracy PUBLIC sortlast_run)

# Everything the program links (the tests link the same).
add_library(sortlast_app INTERFACE)
target_link_libraries(sortlast_app INTERFACE sortlast_calibrate sortlast_accuracy)

# The contract: the program is build/sortlast.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sortlast/commands/*.cpp)
add_executable(sortlast sortlast/main.cpp sortlast/validators.cpp sortlast/python_plot.cpp
               ${command_sources})
target_compile_definitions(sortlast PRIVATE SORTLAST_VERSION="${PROJECT_VERSION}")
target_link_libraries(sortlast PRIVATE sortlast_app CLI11::CLI11 fmt::fmt)
set_target_properties(sortlast PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
