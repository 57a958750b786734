// Small HDF5 helpers shared by every file format: files, groups, attributes and datasets.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <H5Cpp.h>

namespace phigamma::h5 {

// Every function here throws std::runtime_error with a message naming the file, the group and the
// attribute or dataset; none lets an H5::Exception escape. Writers replace an existing attribute or
// dataset of the same name. Handles are taken by const reference because an HDF5 handle is an id:
// const-ness of the handle says nothing about the file (the HDF5 C++ API does the same).

/// int64 matrix, stored like Eigen::MatrixXd.
using Int64Matrix = Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic>;

/// Switch off HDF5's automatic printing of its error stack, so that bad input gives one clean
/// message (ours) instead of a page of library internals. Called by every helper; idempotent.
void silence_errors();

/// "/packing of 'run.h5'": how messages name an object.
std::string describe(const H5::H5Object& obj);

// ---- files and groups -------------------------------------------------------------------------

/// Create (truncate) an HDF5 file for writing.
H5::H5File create_file(const std::string& path);
/// Close a file, flushing everything to disk; throws if that fails (disk full). Use it before
/// committing an AtomicOutput, rather than relying on the destructor, which cannot report errors.
/// All other handles into the file must already be closed.
void close_file(H5::H5File& file);
/// Open an existing HDF5 file read-only. Distinguishes "no such file" from "not an HDF5 file".
H5::H5File open_file(const std::string& path);

/// True if `path` (relative to parent, or absolute from the file root) names a group.
bool has_group(const H5::Group& parent, const std::string& path);
/// Open the group at `path`; throws "no group 'PATH' in 'FILE'" if it is missing.
H5::Group open_group(const H5::Group& parent, const std::string& path);
/// Open the group at `path` ("/a/b/c" or "a/b"), creating it and any missing parents.
H5::Group require_group(const H5::Group& parent, const std::string& path);

// ---- attributes (scalar) ----------------------------------------------------------------------

/// True if obj carries an attribute called `name`.
bool has_attribute(const H5::H5Object& obj, const std::string& name);

/// Write a variable-length UTF-8 string attribute (what h5py writes for a Python str).
void write_string_attribute(const H5::H5Object& obj, const std::string& name,
                            const std::string& value);
/// Read a string attribute, variable-length or fixed-length (padding is stripped).
std::string read_string_attribute(const H5::H5Object& obj, const std::string& name);

/// Write a float64 attribute.
void write_double_attribute(const H5::H5Object& obj, const std::string& name, double value);
/// Read a numeric attribute as double (float of any width; integers are accepted too, since
/// h5py stores `attrs["gamma"] = 0` as an integer).
double read_double_attribute(const H5::H5Object& obj, const std::string& name);

/// Write an int64 attribute.
void write_int64_attribute(const H5::H5Object& obj, const std::string& name, std::int64_t value);
/// Read an integer attribute of any integer type as int64; floats are refused.
std::int64_t read_int64_attribute(const H5::H5Object& obj, const std::string& name);

// ---- datasets ---------------------------------------------------------------------------------

/// True if `path` (relative to parent, or absolute) names a dataset.
bool has_dataset(const H5::Group& parent, const std::string& path);
/// Dimensions of a dataset (empty for a scalar dataset).
std::vector<hsize_t> dataset_shape(const H5::Group& parent, const std::string& name);

/// Write a 1-D float64 dataset.
void write_double_dataset(const H5::Group& parent, const std::string& name,
                          const Eigen::VectorXd& values);
void write_double_dataset(const H5::Group& parent, const std::string& name,
                          const std::vector<double>& values);
/// Read a 1-D numeric dataset as doubles (integers accepted, as for attributes).
Eigen::VectorXd read_double_dataset(const H5::Group& parent, const std::string& name);

/// Write a 1-D int64 dataset.
void write_int64_dataset(const H5::Group& parent, const std::string& name,
                         const std::vector<std::int64_t>& values);
/// Read a 1-D integer dataset of any integer type as int64.
std::vector<std::int64_t> read_int64_dataset(const H5::Group& parent, const std::string& name);

/// Write a 2-D float64 dataset of shape (rows, cols), C order: h5py reads m[i, j] == m(i, j).
void write_double_matrix(const H5::Group& parent, const std::string& name,
                         const Eigen::MatrixXd& values);
/// Read a 2-D numeric dataset (rows, cols) as doubles.
Eigen::MatrixXd read_double_matrix(const H5::Group& parent, const std::string& name);

/// Write a 2-D int64 dataset of shape (rows, cols), C order.
void write_int64_matrix(const H5::Group& parent, const std::string& name,
                        const Int64Matrix& values);
/// Read a 2-D integer dataset (rows, cols) as int64.
Int64Matrix read_int64_matrix(const H5::Group& parent, const std::string& name);

/// Write a 1-D dataset of variable-length UTF-8 strings.
void write_string_dataset(const H5::Group& parent, const std::string& name,
                          const std::vector<std::string>& values);
/// Read a 1-D string dataset, variable-length or fixed-length.
std::vector<std::string> read_string_dataset(const H5::Group& parent, const std::string& name);

}  // namespace phigamma::h5
