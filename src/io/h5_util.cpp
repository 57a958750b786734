// Small HDF5 helpers shared by every file format: files, groups, attributes and datasets.
#include "io/h5_util.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace phigamma::h5 {

namespace {

[[noreturn]] void fail(const std::string& message) { throw std::runtime_error(message); }

/// Run an HDF5 operation, turning any H5::Exception (an unexpected library failure: disk full,
/// corrupt file) into std::runtime_error prefixed by what we were doing.
template <class F>
auto guarded(const std::string& doing, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const H5::Exception& e) {
    fail(doing + ": " + e.getDetailMsg());
  }
}

/// The successive links of a path: "/a/b/c" -> "/a", "/a/b", "/a/b/c"; "a//b" -> "a", "a/b".
std::vector<std::string> link_prefixes(const std::string& path) {
  std::vector<std::string> prefixes;
  std::string prefix = !path.empty() && path.front() == '/' ? "/" : "";
  std::string part;
  auto flush = [&] {
    if (!part.empty() && part != ".") {
      if (!prefix.empty() && prefix != "/") prefix += '/';
      prefix += part;
      prefixes.push_back(prefix);
    }
    part.clear();
  };
  for (char c : path) {
    if (c == '/') {
      flush();
    } else {
      part += c;
    }
  }
  flush();
  return prefixes;
}

/// Type of the object at `path` below parent (absolute paths start at the file root), or
/// H5O_TYPE_UNKNOWN if there is none. Walks the path one link at a time because H5Lexists fails,
/// rather than answering false, when an intermediate link is missing or not a group.
H5O_type_t object_type(const H5::Group& parent, const std::string& path) {
  H5O_type_t type = H5O_TYPE_GROUP;  // "" or "/": the parent or the root itself
  for (const std::string& prefix : link_prefixes(path)) {
    if (type != H5O_TYPE_GROUP) return H5O_TYPE_UNKNOWN;
    if (H5Lexists(parent.getId(), prefix.c_str(), H5P_DEFAULT) <= 0) return H5O_TYPE_UNKNOWN;
    try {
      type = parent.childObjType(prefix);
    } catch (const H5::Exception&) {
      return H5O_TYPE_UNKNOWN;  // dangling soft or external link
    }
  }
  return type;
}

/// "dataset 'x' in /packing of 'run.h5'".
std::string dataset_name(const H5::Group& parent, const std::string& name) {
  return "dataset '" + name + "' in " + describe(parent);
}
std::string attribute_name(const H5::H5Object& obj, const std::string& name) {
  return "attribute '" + name + "' on " + describe(obj);
}

/// What a type class holds, in words.
std::string holds(H5T_class_t c) {
  switch (c) {
    case H5T_INTEGER: return "integers";
    case H5T_FLOAT: return "floating-point numbers";
    case H5T_STRING: return "strings";
    case H5T_COMPOUND: return "compound records";
    case H5T_ENUM: return "enumerated values";
    case H5T_ARRAY: return "arrays";
    case H5T_VLEN: return "variable-length sequences";
    default: return "values of an unsupported type";
  }
}

enum class Want { real, integer, string };

/// Throw unless type class c can be read as `want`. Reals accept integers (exact up to 2^53).
void check_class(H5T_class_t c, Want want, const std::string& what) {
  const bool ok = (want == Want::real && (c == H5T_FLOAT || c == H5T_INTEGER)) ||
                  (want == Want::integer && c == H5T_INTEGER) ||
                  (want == Want::string && c == H5T_STRING);
  if (ok) return;
  const char* expected = want == Want::real      ? "numbers"
                         : want == Want::integer ? "integers"
                                                 : "strings";
  fail(what + " holds " + holds(c) + ", expected " + expected);
}

/// Strip the padding of a fixed-length string as its type says.
std::string unpad(std::string s, H5T_str_t pad) {
  if (pad == H5T_STR_SPACEPAD) {
    s.erase(s.find_last_not_of(' ') + 1);
  } else if (const auto nul = s.find('\0'); nul != std::string::npos) {
    s.erase(nul);
  }
  return s;
}

H5::StrType utf8_vlen_string() {
  H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  t.setCset(H5T_CSET_UTF8);
  return t;
}

// ---- attributes ----

H5::Attribute open_attribute(const H5::H5Object& obj, const std::string& name, Want want) {
  if (!has_attribute(obj, name)) fail("no attribute '" + name + "' on " + describe(obj));
  const std::string what = attribute_name(obj, name);
  H5::Attribute a = guarded("cannot open " + what, [&] { return obj.openAttribute(name); });
  check_class(guarded("cannot read " + what, [&] { return a.getTypeClass(); }), want, what);
  const hssize_t n = guarded("cannot read " + what,
                             [&] { return a.getSpace().getSimpleExtentNpoints(); });
  if (n != 1) fail(what + " holds " + std::to_string(n) + " values, expected one");
  return a;
}

/// Create (replacing an attribute of the same name) and fill a scalar attribute.
void write_attribute(const H5::H5Object& obj, const std::string& name,
                     const H5::DataType& file_type, const H5::DataType& mem_type,
                     const void* buf) {
  silence_errors();
  guarded("cannot write " + attribute_name(obj, name), [&] {
    if (obj.attrExists(name)) obj.removeAttr(name);
    H5::Attribute a = obj.createAttribute(name, file_type, H5::DataSpace(H5S_SCALAR));
    a.write(mem_type, buf);
  });
}

// ---- datasets ----

H5::DataSet open_dataset(const H5::Group& parent, const std::string& name, Want want,
                         int rank, std::vector<hsize_t>& dims) {
  silence_errors();
  const std::string what = dataset_name(parent, name);
  if (!has_dataset(parent, name)) fail("no " + what);
  H5::DataSet ds = guarded("cannot open " + what, [&] { return parent.openDataSet(name); });
  check_class(guarded("cannot read " + what, [&] { return ds.getTypeClass(); }), want, what);
  dims = guarded("cannot read " + what, [&] {
    const H5::DataSpace space = ds.getSpace();
    std::vector<hsize_t> d(static_cast<std::size_t>(space.getSimpleExtentNdims()));
    space.getSimpleExtentDims(d.data());
    return d;
  });
  if (static_cast<int>(dims.size()) != rank) {
    fail(what + " is " + std::to_string(dims.size()) + "-D, expected " + std::to_string(rank) +
         "-D");
  }
  return ds;
}

/// How a dataset of `bytes` bytes is stored. Small ones (most datasets of a map or family file:
/// a family's samples, an event's packings) keep their data in their object header (compact
/// layout), which saves the separate allocation; large ones (the n_gamma x n_phi grids, mostly
/// zeros below the jamming line and runs of equal family ids) are chunked and deflated. Both are
/// read transparently by any HDF5 reader (h5py included).
H5::DSetCreatPropList storage_layout(const std::vector<hsize_t>& dims, hsize_t bytes) {
  constexpr hsize_t kCompactBytes = 8 * 1024;  // below the 64 KiB object-header limit
  constexpr hsize_t kDeflateBytes = 64 * 1024;
  H5::DSetCreatPropList dcpl;
  H5Pset_obj_track_times(dcpl.getId(), 0);  // no creation times: the same data, the same bytes
  // Datasets carry no attributes here: without the hint each object header is allocated with
  // room for them (~180 bytes unused per dataset, 2.4 MB of a map file).
  H5Pset_dset_no_attrs_hint(dcpl.getId(), 1);
  if (bytes == 0 || dims.empty()) return dcpl;
  if (bytes <= kCompactBytes) {
    dcpl.setLayout(H5D_COMPACT);
  } else if (bytes >= kDeflateBytes) {
    std::vector<hsize_t> chunk = dims;
    // Chunks of whole rows, about 64 KiB each.
    const hsize_t row = bytes / dims[0];
    chunk[0] = std::clamp<hsize_t>(kDeflateBytes / std::max<hsize_t>(row, 1), 1, dims[0]);
    dcpl.setChunk(static_cast<int>(chunk.size()), chunk.data());
    dcpl.setShuffle();
    dcpl.setDeflate(6);
  }
  return dcpl;
}

/// Create (replacing a dataset of the same name) and fill a dataset of the given shape.
void write_dataset(const H5::Group& parent, const std::string& name, const H5::DataType& file_type,
                   const H5::DataType& mem_type, const std::vector<hsize_t>& dims,
                   const void* buf) {
  silence_errors();
  const std::string what = dataset_name(parent, name);
  const H5O_type_t existing = object_type(parent, name);
  if (existing != H5O_TYPE_UNKNOWN && existing != H5O_TYPE_DATASET) {
    fail("cannot write " + what + ": an object of that name exists and is not a dataset");
  }
  guarded("cannot write " + what, [&] {
    if (existing == H5O_TYPE_DATASET) parent.unlink(name);
    const H5::DataSpace space(static_cast<int>(dims.size()), dims.data());
    hsize_t n = 1;
    for (hsize_t d : dims) n *= d;
    H5::DSetCreatPropList dcpl = storage_layout(dims, n * file_type.getSize());
    H5::DataSet ds = parent.createDataSet(name, file_type, space, dcpl);
    if (n > 0) {  // an empty Eigen vector may have a null data pointer
      // A type conversion (variable-length strings) otherwise uses a zeroed 1 MiB buffer per
      // write, which dominated writing map checkpoints with many small datasets.
      H5::DSetMemXferPropList xfer;
      const std::size_t bytes = std::max<std::size_t>(4096, static_cast<std::size_t>(n) *
                                                                 std::max(file_type.getSize(), mem_type.getSize()));
      xfer.setBuffer(bytes, nullptr, nullptr);
      ds.write(buf, mem_type, H5::DataSpace::ALL, H5::DataSpace::ALL, xfer);
    }
  });
}

template <class T>
void read_all(const H5::DataSet& ds, const H5::PredType& mem_type, T* buf, std::size_t n,
              const std::string& what) {
  if (n == 0) return;
  guarded("cannot read " + what, [&] { ds.read(buf, mem_type); });
}

}  // namespace

void silence_errors() { H5::Exception::dontPrint(); }

std::string describe(const H5::H5Object& obj) {
  std::string name, file;
  try {
    name = obj.getObjName();
    file = obj.getFileName();
  } catch (const H5::Exception&) {
    return "an HDF5 object";
  }
  if (name == "/") return "the root group of '" + file + "'";
  return name + " of '" + file + "'";
}

// ---- files and groups ----

H5::H5File create_file(const std::string& path) {
  silence_errors();
  try {
    // The 1.8 file format, which stores the links and attributes of small groups in their
    // object header (see require_group): a map file holds ~800 family groups.
    H5::FileAccPropList fapl;
    fapl.setLibverBounds(H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    return H5::H5File(path, H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, fapl);
  } catch (const H5::Exception&) {
    fail("cannot create HDF5 file '" + path + "' (does the directory exist and is it writable?)");
  }
}

void close_file(H5::H5File& file) {
  silence_errors();
  const std::string path = guarded("cannot close an HDF5 file", [&] { return file.getFileName(); });
  guarded("cannot finish writing '" + path + "'", [&] {
    file.flush(H5F_SCOPE_GLOBAL);
    file.close();
  });
}

H5::H5File open_file(const std::string& path) {
  silence_errors();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail("cannot open '" + path + "': no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    fail("cannot open '" + path + "' as an HDF5 file (it is not one, or it is truncated)");
  }
  try {
    return H5::H5File(path, H5F_ACC_RDONLY);
  } catch (const H5::Exception& e) {
    fail("cannot open '" + path + "' as an HDF5 file: " + e.getDetailMsg());
  }
}

bool has_group(const H5::Group& parent, const std::string& path) {
  silence_errors();
  return object_type(parent, path) == H5O_TYPE_GROUP;
}

H5::Group open_group(const H5::Group& parent, const std::string& path) {
  silence_errors();
  const H5O_type_t type = object_type(parent, path);
  // Absolute paths, and paths below the root, read best against the file name alone.
  const bool from_root = (!path.empty() && path.front() == '/') ||
                         guarded("cannot open group '" + path + "'",
                                 [&] { return parent.getObjName() == "/"; });
  std::string in;
  if (from_root) {
    in += '\'';  // appended piecewise: GCC 12 gives a false -Wrestrict for "'" + std::string
    in += guarded("cannot open group '" + path + "'", [&] { return parent.getFileName(); });
    in += '\'';
  } else {
    in = describe(parent);
  }
  if (type == H5O_TYPE_UNKNOWN) fail("no group '" + path + "' in " + in);
  if (type != H5O_TYPE_GROUP) fail("'" + path + "' in " + in + " is not a group");
  return guarded("cannot open group '" + path + "' in " + in,
                 [&] { return parent.openGroup(path.empty() ? "." : path); });
}

H5::Group require_group(const H5::Group& parent, const std::string& path) {
  silence_errors();
  for (const std::string& prefix : link_prefixes(path)) {
    const H5O_type_t type = object_type(parent, prefix);
    if (type == H5O_TYPE_GROUP) continue;
    if (type != H5O_TYPE_UNKNOWN) {
      fail("cannot create group '" + path + "' in " + describe(parent) + ": '" + prefix +
           "' exists and is not a group");
    }
    guarded("cannot create group '" + prefix + "' in " + describe(parent), [&] {
      // Up to 32 links and 32 attributes in the group's object header (compact storage); above
      // that a fractal heap and B-tree (dense). The default switches at 8, and dense storage
      // costs kilobytes per group: a family's samples group holds 16 datasets, a family 18
      // attributes. No creation times, as for datasets.
      const hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
      H5Pset_link_phase_change(gcpl, 32, 24);
      H5Pset_attr_phase_change(gcpl, 32, 24);
      H5Pset_obj_track_times(gcpl, 0);
      const hid_t g = H5Gcreate2(parent.getId(), prefix.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
      H5Pclose(gcpl);
      if (g < 0) throw H5::GroupIException("H5Gcreate2", "failed");
      H5Gclose(g);
    });
  }
  return guarded("cannot open group '" + path + "' in " + describe(parent),
                 [&] { return parent.openGroup(path.empty() ? "." : path); });
}

// ---- attributes ----

bool has_attribute(const H5::H5Object& obj, const std::string& name) {
  silence_errors();
  try {
    return obj.attrExists(name);
  } catch (const H5::Exception&) {
    return false;
  }
}

void write_string_attribute(const H5::H5Object& obj, const std::string& name,
                            const std::string& value) {
  const char* c = value.c_str();
  const H5::StrType type = utf8_vlen_string();
  write_attribute(obj, name, type, type, &c);
}

std::string read_string_attribute(const H5::H5Object& obj, const std::string& name) {
  silence_errors();
  const H5::Attribute a = open_attribute(obj, name, Want::string);
  return guarded("cannot read " + attribute_name(obj, name), [&] {
    // Reading with the attribute's own type means no conversion between character sets or
    // lengths: HDF5 only hands us the bytes, and we strip the padding ourselves.
    const H5::StrType type = a.getStrType();
    if (type.isVariableStr()) {
      char* c = nullptr;
      a.read(type, &c);
      std::string s = c ? c : "";
      H5free_memory(c);
      return s;
    }
    std::string s(type.getSize(), '\0');
    a.read(type, s.data());
    return unpad(std::move(s), type.getStrpad());
  });
}

void write_double_attribute(const H5::H5Object& obj, const std::string& name, double value) {
  write_attribute(obj, name, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, &value);
}

double read_double_attribute(const H5::H5Object& obj, const std::string& name) {
  silence_errors();
  const H5::Attribute a = open_attribute(obj, name, Want::real);
  double v = 0;
  guarded("cannot read " + attribute_name(obj, name),
          [&] { a.read(H5::PredType::NATIVE_DOUBLE, &v); });
  return v;
}

void write_int64_attribute(const H5::H5Object& obj, const std::string& name, std::int64_t value) {
  write_attribute(obj, name, H5::PredType::STD_I64LE, H5::PredType::NATIVE_INT64, &value);
}

std::int64_t read_int64_attribute(const H5::H5Object& obj, const std::string& name) {
  silence_errors();
  const H5::Attribute a = open_attribute(obj, name, Want::integer);
  std::int64_t v = 0;
  guarded("cannot read " + attribute_name(obj, name),
          [&] { a.read(H5::PredType::NATIVE_INT64, &v); });
  return v;
}

// ---- datasets ----

bool has_dataset(const H5::Group& parent, const std::string& path) {
  silence_errors();
  return object_type(parent, path) == H5O_TYPE_DATASET;
}

std::vector<hsize_t> dataset_shape(const H5::Group& parent, const std::string& name) {
  silence_errors();
  const std::string what = dataset_name(parent, name);
  if (!has_dataset(parent, name)) fail("no " + what);
  return guarded("cannot read " + what, [&] {
    const H5::DataSpace space = parent.openDataSet(name).getSpace();
    std::vector<hsize_t> d(static_cast<std::size_t>(space.getSimpleExtentNdims()));
    space.getSimpleExtentDims(d.data());
    return d;
  });
}

void write_double_dataset(const H5::Group& parent, const std::string& name,
                          const Eigen::VectorXd& values) {
  write_dataset(parent, name, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE,
                {static_cast<hsize_t>(values.size())}, values.data());
}

void write_double_dataset(const H5::Group& parent, const std::string& name,
                          const std::vector<double>& values) {
  write_dataset(parent, name, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE,
                {values.size()}, values.data());
}

Eigen::VectorXd read_double_dataset(const H5::Group& parent, const std::string& name) {
  std::vector<hsize_t> dims;
  const H5::DataSet ds = open_dataset(parent, name, Want::real, 1, dims);
  Eigen::VectorXd v(static_cast<Eigen::Index>(dims[0]));
  read_all(ds, H5::PredType::NATIVE_DOUBLE, v.data(), dims[0], dataset_name(parent, name));
  return v;
}

void write_int64_dataset(const H5::Group& parent, const std::string& name,
                         const std::vector<std::int64_t>& values) {
  write_dataset(parent, name, H5::PredType::STD_I64LE, H5::PredType::NATIVE_INT64,
                {values.size()}, values.data());
}

std::vector<std::int64_t> read_int64_dataset(const H5::Group& parent, const std::string& name) {
  std::vector<hsize_t> dims;
  const H5::DataSet ds = open_dataset(parent, name, Want::integer, 1, dims);
  std::vector<std::int64_t> v(dims[0]);
  read_all(ds, H5::PredType::NATIVE_INT64, v.data(), dims[0], dataset_name(parent, name));
  return v;
}

// HDF5 stores C order (last index fastest); Eigen defaults to column-major, so copy through a
// row-major matrix to keep element (i, j) at h5py's m[i, j].
using RowMajorXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMajorXi64 = Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void write_double_matrix(const H5::Group& parent, const std::string& name,
                         const Eigen::MatrixXd& values) {
  const RowMajorXd m = values;
  write_dataset(parent, name, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE,
                {static_cast<hsize_t>(m.rows()), static_cast<hsize_t>(m.cols())}, m.data());
}

Eigen::MatrixXd read_double_matrix(const H5::Group& parent, const std::string& name) {
  std::vector<hsize_t> dims;
  const H5::DataSet ds = open_dataset(parent, name, Want::real, 2, dims);
  RowMajorXd m(static_cast<Eigen::Index>(dims[0]), static_cast<Eigen::Index>(dims[1]));
  read_all(ds, H5::PredType::NATIVE_DOUBLE, m.data(), dims[0] * dims[1],
           dataset_name(parent, name));
  return m;
}

void write_int64_matrix(const H5::Group& parent, const std::string& name,
                        const Int64Matrix& values) {
  const RowMajorXi64 m = values;
  write_dataset(parent, name, H5::PredType::STD_I64LE, H5::PredType::NATIVE_INT64,
                {static_cast<hsize_t>(m.rows()), static_cast<hsize_t>(m.cols())}, m.data());
}

Int64Matrix read_int64_matrix(const H5::Group& parent, const std::string& name) {
  std::vector<hsize_t> dims;
  const H5::DataSet ds = open_dataset(parent, name, Want::integer, 2, dims);
  RowMajorXi64 m(static_cast<Eigen::Index>(dims[0]), static_cast<Eigen::Index>(dims[1]));
  read_all(ds, H5::PredType::NATIVE_INT64, m.data(), dims[0] * dims[1],
           dataset_name(parent, name));
  return m;
}

void write_string_dataset(const H5::Group& parent, const std::string& name,
                          const std::vector<std::string>& values) {
  std::vector<const char*> ptrs;
  ptrs.reserve(values.size());
  for (const std::string& s : values) ptrs.push_back(s.c_str());
  const H5::StrType type = utf8_vlen_string();
  write_dataset(parent, name, type, type, {values.size()}, ptrs.data());
}

std::vector<std::string> read_string_dataset(const H5::Group& parent, const std::string& name) {
  std::vector<hsize_t> dims;
  const H5::DataSet ds = open_dataset(parent, name, Want::string, 1, dims);
  const std::size_t n = dims[0];
  std::vector<std::string> out;
  out.reserve(n);
  if (n == 0) return out;
  guarded("cannot read " + dataset_name(parent, name), [&] {
    const H5::StrType type = ds.getStrType();  // read as stored: no character-set conversion
    if (type.isVariableStr()) {
      std::vector<char*> c(n, nullptr);
      ds.read(c.data(), type);
      for (char* s : c) {
        out.emplace_back(s ? s : "");
        H5free_memory(s);
      }
    } else {
      const std::size_t width = type.getSize();
      std::string buf(n * width, '\0');
      ds.read(buf.data(), type);
      for (std::size_t i = 0; i < n; ++i) {
        out.push_back(unpad(buf.substr(i * width, width), type.getStrpad()));
      }
    }
  });
  return out;
}

}  // namespace phigamma::h5
