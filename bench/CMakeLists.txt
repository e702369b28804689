# Speed is measured here, not in unit tests (timed tests flake on shared machines).
add_executable(sortlast-bench kernels_bench.cpp render_bench.cpp codec_bench.cpp
               memory_levels_bench.cpp trace_bench.cpp
               bandwidth_report.cpp)
# sortlast_study: render_bench reads its scenes from the scenario files, as the program does
target_link_libraries(sortlast-bench PRIVATE sortlast_kernels sortlast_study benchmark::benchmark
                      fmt::fmt)
set_target_properties(sortlast-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
