# build/sortlast-mpi: the methods on real MPI ranks. Built when an MPI is found (Debian:
# libopenmpi-dev, installed by tools/setup.sh). It links the model's pure part and the scene
# and case code, never SimGrid: libsimgrid exports SMPI's MPI_* symbols, which would shadow
# the real library's.
add_executable(sortlast-mpi main.cpp mpi_case.cpp mpi_transport.cpp)
target_include_directories(sortlast-mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sortlast-mpi PRIVATE sortlast_io sortlast_model MPI::MPI_CXX CLI11::CLI11
                      fmt::fmt)
set_target_properties(sortlast-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
