# SimGrid glue: platforms, cost model, actors and the engine owner.
add_library(sortlast_sim STATIC
  analytic_model.cpp
  dag_model.cpp
  network_bound.cpp
  compositing_actor.cpp
  cost_model.cpp
  platform.cpp
  simulation.cpp
  toml_file.cpp
  work_source.cpp
  system_model.cpp
  case_run.cpp
)
target_include_directories(sortlast_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sortlast_sim PUBLIC sortlast_kernels PkgConfig::SIMGRID Boost::boost
                      tomlplusplus::tomlplusplus fmt::fmt)
