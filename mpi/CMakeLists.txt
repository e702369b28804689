# The MPI backend: the same method code as the simulator (sim/model/round_driver.hpp) on real MPI
# ranks. It links the model's pure part and the scene and case code, never the S4U glue:
# libsimgrid exports SMPI's MPI_* symbols, which would shadow the real library's.
set(mpi_sources main.cpp mpi_case.cpp mpi_transport.cpp ping_pong.cpp)

# build/sortlast-mpi, on a real MPI (Debian: libopenmpi-dev, installed by tools/setup.sh).
if(MPI_CXX_FOUND)
  add_executable(sortlast-mpi ${mpi_sources})
  target_include_directories(sortlast-mpi PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(sortlast-mpi PRIVATE sortlast_study sortlast_model MPI::MPI_CXX CLI11::CLI11
                        fmt::fmt Eigen3::Eigen)
  set_target_properties(sortlast-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
else()
  message(STATUS "sortlast: no MPI found, build/sortlast-mpi is not built")
endif()

# build/sortlast-smpi: the same program against SimGrid's SMPI, run by smpirun (which loads it
# once per simulated rank, so it is a module, privatized by dlopen). Compute is charged with the
# scenario's cost model (smpi_execute_flops), never measured on this host.
# tools/smpi-crosscheck.sh runs it beside the S4U simulator.
find_path(SMPI_INCLUDE_DIR mpi.h PATHS /usr/include/smpi ${SIMGRID_INCLUDE_DIRS}/smpi NO_DEFAULT_PATH)
if(SMPI_INCLUDE_DIR)
  add_library(sortlast-smpi MODULE ${mpi_sources})
  target_include_directories(sortlast-smpi BEFORE PRIVATE ${SMPI_INCLUDE_DIR})
  target_include_directories(sortlast-smpi PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(sortlast-smpi PRIVATE SORTLAST_SMPI)
  target_link_libraries(sortlast-smpi PRIVATE sortlast_study sortlast_model PkgConfig::SIMGRID
                        CLI11::CLI11 fmt::fmt Eigen3::Eigen)
  target_link_options(sortlast-smpi PRIVATE -Wl,-z,defs)
  set_target_properties(sortlast-smpi PROPERTIES PREFIX "" SUFFIX ""
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
