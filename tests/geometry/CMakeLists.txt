# Tests of src/geometry.
