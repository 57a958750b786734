# The phigamma command-line program (thin: parse, build, call the library, write files).
add_executable(phigamma
  phigamma.cpp
  cmd_jam.cpp
  cmd_eval.cpp
  cmd_relax.cpp
  cmd_modulus.cpp
  cmd_modes.cpp
  cmd_family.cpp
  cmd_map.cpp
  cmd_ensemble.cpp
  mpi_world.cpp
)
target_link_libraries(phigamma PRIVATE phigamma::core phigamma::io CLI11::CLI11)
target_compile_options(phigamma PRIVATE -Wall -Wextra)
if(MPI_CXX_FOUND)
  target_link_libraries(phigamma PRIVATE MPI::MPI_CXX)
  target_compile_definitions(phigamma PRIVATE PHIGAMMA_HAVE_MPI)
endif()
