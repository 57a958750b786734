# The phigamma library: physics core (no I/O) in layers, plus the io layer on top.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.hpp @ONLY)
add_custom_target(phigamma_git_hash ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/git_hash.hpp.in
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/git_hash.hpp -P ${CMAKE_CURRENT_SOURCE_DIR}/git_hash.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/git_hash.hpp
  COMMENT "git hash for provenance")

add_library(phigamma_core
  geometry/box.cpp
  geometry/image_shifts.cpp
  geometry/focus_segment.cpp
  geometry/segment_distance.cpp
  geometry/segment_intersection.cpp
  geometry/pair_images.cpp
  geometry/broad_phase.cpp
  model/packing.cpp
  model/terms.cpp
  model/energy.cpp
  model/stress.cpp
  model/affine.cpp
  model/neighbour_list.cpp
  model/contact_network.cpp
  model/crossings.cpp
  minimize/fire.cpp
  minimize/newton.cpp
  minimize/packing_objective.cpp
  minimize/relax.cpp
  minimize/relax_at_pressure.cpp
  minimize/saddle_step.cpp
  minimize/slides.cpp
  minimize/trust_region.cpp
  mechanics/rattlers.cpp
  mechanics/state_summary.cpp
  util/sparse_eigen.cpp
  mechanics/gauged_sparse.cpp
  mechanics/linear_response.cpp
  mechanics/strain_steps.cpp
  mechanics/network_margin.cpp
  mechanics/appendix_modulus.cpp
  mechanics/modes.cpp
  mechanics/modulus_report.cpp
  protocols/initial_condition.cpp
  protocols/compression.cpp
  analysis/linear_fit.cpp
  analysis/root_bracket.cpp
  analysis/scaling_fit.cpp
  ensemble/modulus_split.cpp
  ensemble/seed_run.cpp
  ensemble/ensemble_statistics.cpp
  continuation/path.cpp
  continuation/records.cpp
  continuation/frozen_network.cpp
  continuation/test_functions.cpp
  continuation/stress_dilatancy.cpp
  continuation/engine.cpp
  continuation/engine_family.cpp
  continuation/engine_events.cpp
  continuation/engine_jumps.cpp
  continuation/stepper.cpp
  continuation/compression_path.cpp
  maps/phi_gamma_map.cpp
)
target_include_directories(phigamma_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_features(phigamma_core PUBLIC cxx_std_20)
target_link_libraries(phigamma_core PUBLIC Eigen3::Eigen GSL::gsl Threads::Threads PRIVATE CGAL::CGAL)
target_compile_options(phigamma_core PRIVATE -Wall -Wextra)
add_library(phigamma::core ALIAS phigamma_core)
add_dependencies(phigamma_core phigamma_git_hash)

add_subdirectory(io)
