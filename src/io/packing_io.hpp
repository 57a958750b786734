// Packing groups and single-packing files in HDF5 (docs FORMATS.md, "Packing file").
#pragma once

#include <string>

#include <H5Cpp.h>

#include "io/provenance.hpp"
#include "model/packing.hpp"

namespace phigamma {

/// Write p into the group g in the layout of FORMATS.md: attributes `N` (int64), `shape`,
/// `aspect_ratio`, `L`, `gamma`, `epsilon` and the derived `phi` = sum_i a_i / L^2 (float64);
/// float64 datasets `x`, `y`, `theta` (zeros for disks), `sigma`, `half_length`, each of length N.
/// Throws std::invalid_argument if p is not a valid packing (see validate()), std::runtime_error
/// if HDF5 fails.
void write_packing(const H5::Group& g, const Packing& p);

/// Read the packing stored in g and check it: every attribute and dataset present with a usable
/// type (integer N of any width; float attributes of any width, or integers), a known shape, all
/// datasets of length N, then validate(). `phi` is derived and therefore not required; `theta` of
/// disks is ignored. `where` names the group in messages (default: "/packing of 'FILE'").
/// Throws std::runtime_error with a message naming the file, group and offending item.
Packing read_packing(const H5::Group& g, const std::string& where = "");

/// Write a file holding one packing at /packing, with provenance on the root group. The file is
/// written under a temporary name and renamed when complete (AtomicOutput), so `path` is either
/// the old file or the complete new one.
void write_packing_file(const std::string& path, const Packing& p, const Provenance& prov);

/// Read the packing at `group` of the HDF5 file `path`, checked as by read_packing(). Throws
/// std::runtime_error: "cannot open 'PATH': no such file", "cannot open 'PATH' as an HDF5 file",
/// "no group '/packing' in 'PATH'", or the errors of read_packing().
Packing read_packing_file(const std::string& path, const std::string& group = "/packing");

}  // namespace phigamma
