# HDF5 / JSON input and output (the only layer that touches files).
