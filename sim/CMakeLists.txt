# The simulator, one library per folder; includes are rooted at the project ("sim/model/...").
#   model/    the pure part (no SimGrid, no MPI): cost model, platform files, system model, work
#             sources and the round driver every transport shares. The MPI backend links only
#             this.
#   analytic/ the ladder's engine-free rungs: the closed form, the contention-free task graph
#             (dag) and the network bound. No SimGrid either.
#   simgrid/  SimGrid glue: the engine owner, the platform builder, the S4U transport and actors.
# A topology is one file in model/topologies/ and one in simgrid/zones/ plus a line in
# model/topologies/topology_list.def: both folders are globbed (docs/extending.md).
file(GLOB topology_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/model/topologies/*.cpp)
file(GLOB zone_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/simgrid/zones/*.cpp)
add_library(sortlast_model STATIC
  model/cost_model.cpp
  model/platform_file.cpp
  model/round_driver.cpp
  model/system_model.cpp
  model/toml_file.cpp
  model/topology.cpp
  model/work_source.cpp
  model/xml_platform_spec.cpp
  ${topology_sources}
)
target_include_directories(sortlast_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sortlast_model PUBLIC sortlast_kernels tomlplusplus::tomlplusplus fmt::fmt)

add_library(sortlast_analytic STATIC
  analytic/analytic_model.cpp
  analytic/dag_model.cpp
  analytic/network_bound.cpp
)
target_link_libraries(sortlast_analytic PUBLIC sortlast_model PRIVATE Boost::boost)

add_library(sortlast_sim STATIC
  simgrid/activity_replay.cpp
  simgrid/case_run.cpp
  simgrid/compositing_actor.cpp
  simgrid/platform_build.cpp
  simgrid/s4u_transport.cpp
  simgrid/simulation.cpp
  simgrid/xml_platform.cpp
  ${zone_sources}
)
target_link_libraries(sortlast_sim PUBLIC sortlast_model PkgConfig::SIMGRID)
