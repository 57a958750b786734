# HDF5 / JSON input and output (the only layer that touches files).
add_library(phigamma_io
  atomic_file.cpp
  h5_util.cpp
  provenance.cpp
  packing_io.cpp
  family_io.cpp
  json_config.cpp
  map_io.cpp
  ensemble_io.cpp
  json_report.cpp
  progress.cpp
)
# FindHDF5's HDF5::HDF5 carries ${HDF5_LIBRARIES}, which holds libhdf5_cpp as well as libhdf5
# because the top level asks for COMPONENTS C CXX; its include dirs cover H5Cpp.h.
target_link_libraries(phigamma_io PUBLIC phigamma::core HDF5::HDF5 nlohmann_json::nlohmann_json)
target_compile_options(phigamma_io PRIVATE -Wall -Wextra)
add_library(phigamma::io ALIAS phigamma_io)
