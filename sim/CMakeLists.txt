# The model's pure part (no SimGrid, no MPI): cost model, platform files, system model, work
# sources and the round driver every transport shares. The MPI backend links only this.
add_library(sortlast_model STATIC
  cost_model.cpp
  platform_file.cpp
  round_driver.cpp
  system_model.cpp
  toml_file.cpp
  work_source.cpp
)
target_include_directories(sortlast_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sortlast_model PUBLIC sortlast_kernels tomlplusplus::tomlplusplus fmt::fmt)

# SimGrid glue: the engine owner, the S4U transport and actors, and the models built on them.
add_library(sortlast_sim STATIC
  analytic_model.cpp
  case_run.cpp
  compositing_actor.cpp
  dag_model.cpp
  network_bound.cpp
  platform_build.cpp
  s4u_transport.cpp
  simulation.cpp
)
target_include_directories(sortlast_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sortlast_sim PUBLIC sortlast_model PkgConfig::SIMGRID Boost::boost)
