// Tests of src/io/h5_util: round trips of every helper, stored layout, and the error messages.
#include "io/h5_util.hpp"

#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/scratch.hpp"

namespace phigamma {
namespace {

using test::contains;
using test::runtime_error_of;
using test::ScratchDir;

/// A scratch directory holding one freshly created HDF5 file.
class io_H5Util : public ::testing::Test {
 protected:
  ScratchDir dir;
  std::string path = dir.file("t.h5");
  H5::H5File file = h5::create_file(path);
};

TEST_F(io_H5Util, StringAttributeRoundTripAsVariableLengthUtf8) {
  const std::string text = "phi = 0.84, \xCF\x86\xCE\xB3";  // UTF-8 "phi gamma" letters
  h5::write_string_attribute(file, "note", text);
  h5::write_string_attribute(file, "empty", "");
  EXPECT_EQ(h5::read_string_attribute(file, "note"), text);
  EXPECT_EQ(h5::read_string_attribute(file, "empty"), "");
  // What h5py writes for a str: variable length, UTF-8, scalar.
  const H5::Attribute a = file.openAttribute("note");
  const H5::StrType t = a.getStrType();
  EXPECT_TRUE(t.isVariableStr());
  EXPECT_EQ(t.getCset(), H5T_CSET_UTF8);
  EXPECT_EQ(a.getSpace().getSimpleExtentType(), H5S_SCALAR);
}

TEST_F(io_H5Util, FixedLengthStringAttributesAreReadWithoutPadding) {
  const std::string text = "circulo-line";
  for (const H5T_str_t pad : {H5T_STR_NULLPAD, H5T_STR_NULLTERM, H5T_STR_SPACEPAD}) {
    H5::StrType t(H5::PredType::C_S1, 20);
    t.setStrpad(pad);
    std::string buf(20, pad == H5T_STR_SPACEPAD ? ' ' : '\0');
    std::memcpy(buf.data(), text.data(), text.size());
    const std::string name = "fixed" + std::to_string(static_cast<int>(pad));
    file.createAttribute(name, t, H5::DataSpace(H5S_SCALAR)).write(t, buf.data());
    EXPECT_EQ(h5::read_string_attribute(file, name), text) << "padding " << pad;
  }
}

TEST_F(io_H5Util, NumericAttributesRoundTripBitExact) {
  const double d = 0.1 + 1e-17, tiny = -4.9e-324;
  const std::int64_t big = std::numeric_limits<std::int64_t>::min();
  h5::write_double_attribute(file, "d", d);
  h5::write_double_attribute(file, "tiny", tiny);
  h5::write_int64_attribute(file, "big", big);
  EXPECT_EQ(h5::read_double_attribute(file, "d"), d);
  EXPECT_EQ(h5::read_double_attribute(file, "tiny"), tiny);
  EXPECT_EQ(h5::read_int64_attribute(file, "big"), big);
  EXPECT_EQ(file.openAttribute("big").getIntType().getSize(), 8u);
  EXPECT_EQ(file.openAttribute("d").getFloatType().getSize(), 8u);
}

TEST_F(io_H5Util, WritingAnAttributeAgainReplacesIt) {
  h5::write_double_attribute(file, "x", 1.0);
  h5::write_string_attribute(file, "x", "now a string");
  EXPECT_EQ(h5::read_string_attribute(file, "x"), "now a string");
}

TEST_F(io_H5Util, IntegerAttributesOfOtherWidthsAreAccepted) {
  const int value = -7;
  file.createAttribute("i32", H5::PredType::STD_I32BE, H5::DataSpace(H5S_SCALAR))
      .write(H5::PredType::NATIVE_INT, &value);
  EXPECT_EQ(h5::read_int64_attribute(file, "i32"), -7);
  EXPECT_EQ(h5::read_double_attribute(file, "i32"), -7.0);  // h5py's attrs["gamma"] = 0 case
  const float f = 0.5f;
  file.createAttribute("f32", H5::PredType::IEEE_F32LE, H5::DataSpace(H5S_SCALAR))
      .write(H5::PredType::NATIVE_FLOAT, &f);
  EXPECT_EQ(h5::read_double_attribute(file, "f32"), 0.5);
}

TEST_F(io_H5Util, AttributeErrorsNameTheAttributeTheGroupAndTheFile) {
  const H5::Group g = h5::require_group(file, "/packing");
  h5::write_double_attribute(g, "N", 6.0);
  h5::write_int64_attribute(g, "count", 3);

  std::string msg = runtime_error_of([&] { h5::read_int64_attribute(g, "N"); });
  EXPECT_TRUE(contains(msg, "attribute 'N' on /packing of '" + path + "'"));
  EXPECT_TRUE(contains(msg, "floating-point numbers, expected integers"));

  msg = runtime_error_of([&] { h5::read_string_attribute(g, "count"); });
  EXPECT_TRUE(contains(msg, "holds integers, expected strings"));

  msg = runtime_error_of([&] { h5::read_double_attribute(g, "L"); });
  EXPECT_TRUE(contains(msg, "no attribute 'L' on /packing of '" + path + "'"));
  EXPECT_FALSE(h5::has_attribute(g, "L"));
  EXPECT_TRUE(h5::has_attribute(g, "N"));

  const double three[] = {1, 2, 3};
  const hsize_t dims[] = {3};
  g.createAttribute("vec", H5::PredType::IEEE_F64LE, H5::DataSpace(1, dims))
      .write(H5::PredType::NATIVE_DOUBLE, three);
  msg = runtime_error_of([&] { h5::read_double_attribute(g, "vec"); });
  EXPECT_TRUE(contains(msg, "holds 3 values, expected one"));
}

TEST_F(io_H5Util, DoubleDatasetsRoundTripFromEigenAndStdVector) {
  Eigen::VectorXd v(4);
  v << 0.1, -2.5e-310, 1e300, -0.0;
  h5::write_double_dataset(file, "eigen", v);
  h5::write_double_dataset(file, "std", std::vector<double>{3.0, 1.0 / 3.0});
  h5::write_double_dataset(file, "empty", Eigen::VectorXd());
  const Eigen::VectorXd r = h5::read_double_dataset(file, "eigen");
  ASSERT_EQ(r.size(), 4);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(std::memcmp(&r[i], &v[i], sizeof(double)), 0) << i;
  const Eigen::VectorXd s = h5::read_double_dataset(file, "std");
  ASSERT_EQ(s.size(), 2);
  EXPECT_EQ(s[1], 1.0 / 3.0);
  EXPECT_EQ(h5::read_double_dataset(file, "empty").size(), 0);
  EXPECT_EQ(h5::dataset_shape(file, "eigen"), std::vector<hsize_t>{4});
}

TEST_F(io_H5Util, WritingADatasetAgainReplacesIt) {
  h5::write_double_dataset(file, "x", std::vector<double>{1, 2, 3});
  h5::write_double_dataset(file, "x", std::vector<double>{4, 5});
  EXPECT_EQ(h5::read_double_dataset(file, "x"), Eigen::Vector2d(4, 5));
}

TEST_F(io_H5Util, Int64DatasetsRoundTrip) {
  const std::vector<std::int64_t> v = {-1, 0, std::numeric_limits<std::int64_t>::max(), 42};
  h5::write_int64_dataset(file, "family", v);
  EXPECT_EQ(h5::read_int64_dataset(file, "family"), v);
  EXPECT_EQ(file.openDataSet("family").getIntType().getSize(), 8u);
  h5::write_double_dataset(file, "reals", std::vector<double>{1.5});
  const std::string msg = runtime_error_of([&] { h5::read_int64_dataset(file, "reals"); });
  EXPECT_TRUE(contains(msg, "dataset 'reals'"));
  EXPECT_TRUE(contains(msg, "expected integers"));
}

TEST_F(io_H5Util, DoubleMatrixIsStoredRowsByColumnsInCOrder) {
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  h5::write_double_matrix(file, "P", m);
  EXPECT_EQ(h5::dataset_shape(file, "P"), (std::vector<hsize_t>{2, 3}));
  // The raw buffer is C order, so h5py's P[0, 1] is m(0, 1) = 2.
  double raw[6];
  file.openDataSet("P").read(raw, H5::PredType::NATIVE_DOUBLE);
  EXPECT_EQ(raw[1], 2.0);
  EXPECT_EQ(raw[3], 4.0);
  EXPECT_EQ(h5::read_double_matrix(file, "P"), m);
}

TEST_F(io_H5Util, Int64MatrixRoundTripKeepsShape) {
  h5::Int64Matrix m(3, 2);
  m << -1, 0, 7, -1, 2, std::numeric_limits<std::int64_t>::max();
  h5::write_int64_matrix(file, "family", m);
  EXPECT_EQ(h5::dataset_shape(file, "family"), (std::vector<hsize_t>{3, 2}));
  std::int64_t raw[6];
  file.openDataSet("family").read(raw, H5::PredType::NATIVE_INT64);
  EXPECT_EQ(raw[1], 0);
  EXPECT_EQ(raw[2], 7);
  EXPECT_EQ(h5::read_int64_matrix(file, "family"), m);
}

TEST_F(io_H5Util, SmallDatasetsAreCompactAndLargeGridsDeflatedByRows) {
  h5::write_double_dataset(file, "gamma", std::vector<double>(16, 0.5));
  Eigen::MatrixXd grid = Eigen::MatrixXd::Zero(401, 401);
  grid.bottomRightCorner(200, 150).setConstant(1e-3);
  h5::write_double_matrix(file, "P", grid);
  const H5::DSetCreatPropList small = file.openDataSet("gamma").getCreatePlist();
  EXPECT_EQ(small.getLayout(), H5D_COMPACT);
  // Its object header has no room left for attributes (datasets carry none here).
  H5O_info_t oinfo;
  ASSERT_GE(H5Oget_info_by_name2(file.getId(), "gamma", &oinfo, H5O_INFO_HDR, H5P_DEFAULT), 0);
  std::printf("[ measured ] compact dataset of 16 doubles: object header %llu bytes, %llu free\n",
              static_cast<unsigned long long>(oinfo.hdr.space.total), static_cast<unsigned long long>(oinfo.hdr.space.free));
  EXPECT_LT(oinfo.hdr.space.free, 64u);
  const H5::DSetCreatPropList large = file.openDataSet("P").getCreatePlist();
  ASSERT_EQ(large.getLayout(), H5D_CHUNKED);
  hsize_t chunk[2] = {0, 0};
  large.getChunk(2, chunk);
  EXPECT_EQ(chunk[1], 401u);  // whole rows
  EXPECT_GE(chunk[0], 1u);
  EXPECT_EQ(large.getNfilters(), 2);  // shuffle and deflate
  // Stored far below its 1.28 MB (mostly zeros), and read back exactly.
  EXPECT_LT(file.openDataSet("P").getStorageSize(), 100000u);
  EXPECT_EQ(h5::read_double_matrix(file, "P"), grid);
}

TEST_F(io_H5Util, GroupsOfUpTo32LinksAndAttributesKeepThemInTheirHeader) {
  const H5::Group g = h5::require_group(file, "/families/0/samples");
  // std::string(1, c) + ...: GCC 12 warns (-Wrestrict, a false positive) on "d" + std::to_string(k).
  for (int k = 0; k < 16; ++k) h5::write_double_dataset(g, std::string(1, 'd') + std::to_string(k), std::vector<double>{1.0 * k});
  for (int k = 0; k < 18; ++k) h5::write_double_attribute(g, std::string(1, 'a') + std::to_string(k), k);
  H5G_info_t info;
  ASSERT_GE(H5Gget_info(g.getId(), &info), 0);
  EXPECT_EQ(info.storage_type, H5G_STORAGE_TYPE_COMPACT);
  EXPECT_EQ(info.nlinks, 16u);
  H5O_info_t oinfo;
  ASSERT_GE(H5Oget_info2(g.getId(), &oinfo, H5O_INFO_ALL), 0);
  EXPECT_EQ(oinfo.meta_size.attr.heap_size, 0u);  // no dense attribute storage
  EXPECT_EQ(h5::read_double_attribute(g, "a17"), 17.0);
}

TEST_F(io_H5Util, RankIsChecked) {
  h5::write_double_matrix(file, "P", Eigen::MatrixXd::Zero(2, 2));
  h5::write_double_dataset(file, "v", std::vector<double>{1, 2});
  EXPECT_TRUE(contains(runtime_error_of([&] { h5::read_double_dataset(file, "P"); }),
                       "is 2-D, expected 1-D"));
  EXPECT_TRUE(contains(runtime_error_of([&] { h5::read_double_matrix(file, "v"); }),
                       "is 1-D, expected 2-D"));
}

TEST_F(io_H5Util, StringDatasetsRoundTripAndFixedLengthIsAccepted) {
  const std::vector<std::string> kinds = {"contact_open", "", "type_change", "instability"};
  h5::write_string_dataset(file, "kind", kinds);
  EXPECT_EQ(h5::read_string_dataset(file, "kind"), kinds);
  EXPECT_TRUE(file.openDataSet("kind").getStrType().isVariableStr());
  h5::write_string_dataset(file, "none", {});
  EXPECT_TRUE(h5::read_string_dataset(file, "none").empty());

  // numpy's "S5" array: fixed length, NUL padded.
  H5::StrType t(H5::PredType::C_S1, 5);
  t.setStrpad(H5T_STR_NULLPAD);
  const char buf[] = "point" "jump\0";
  const hsize_t dims[] = {2};
  file.createDataSet("change", t, H5::DataSpace(1, dims)).write(buf, t);
  EXPECT_EQ(h5::read_string_dataset(file, "change"), (std::vector<std::string>{"point", "jump"}));
}

TEST_F(io_H5Util, NestedGroupsAreCreatedOnDemand) {
  EXPECT_FALSE(h5::has_group(file, "/a/b/c"));
  EXPECT_FALSE(h5::has_dataset(file, "/a/b/c/x"));  // missing parents: false, not an error
  const H5::Group c = h5::require_group(file, "/a/b/c");
  EXPECT_TRUE(h5::has_group(file, "/a/b/c"));
  EXPECT_TRUE(h5::has_group(file, "a/b"));
  h5::write_double_dataset(c, "x", std::vector<double>{1});
  EXPECT_TRUE(h5::has_dataset(file, "/a/b/c/x"));
  EXPECT_FALSE(h5::has_group(file, "/a/b/c/x"));
  EXPECT_FALSE(h5::has_dataset(file, "/a/b"));
  // Opening again, relative to an inner group, finds the same objects.
  const H5::Group b = h5::require_group(file, "a/b");
  EXPECT_TRUE(h5::has_dataset(h5::require_group(b, "c"), "x"));
  EXPECT_EQ(h5::describe(h5::require_group(b, "c/d")), "/a/b/c/d of '" + path + "'");
}

TEST_F(io_H5Util, GroupsCannotBeCreatedThroughADataset) {
  h5::write_double_dataset(file, "x", std::vector<double>{1});
  EXPECT_TRUE(contains(runtime_error_of([&] { h5::require_group(file, "/x/y"); }),
                       "'/x' exists and is not a group"));
  EXPECT_TRUE(contains(runtime_error_of([&] { h5::open_group(file, "/x"); }), "is not a group"));
  EXPECT_TRUE(contains(runtime_error_of([&] { h5::open_group(file, "/nope"); }),
                       "no group '/nope' in '" + path + "'"));
  h5::require_group(file, "g");
  EXPECT_TRUE(contains(
      runtime_error_of([&] { h5::write_double_dataset(file, "g", Eigen::VectorXd()); }),
      "is not a dataset"));
  EXPECT_TRUE(h5::has_group(file, "g"));  // not deleted to make room
}

TEST_F(io_H5Util, MissingDatasetIsNamed) {
  const H5::Group g = h5::require_group(file, "/events");
  EXPECT_TRUE(contains(runtime_error_of([&] { h5::read_double_dataset(g, "gamma"); }),
                       "no dataset 'gamma' in /events of '" + path + "'"));
}

TEST(io_H5File, OpeningDistinguishesMissingFilesFromNonHdf5Files) {
  ScratchDir dir;
  const std::string missing = dir.file("missing.h5");
  EXPECT_TRUE(contains(runtime_error_of([&] { h5::open_file(missing); }),
                       "cannot open '" + missing + "': no such file"));
  const std::string text = dir.file("notes.h5");
  test::write_text(text, "this is not HDF5\n");
  EXPECT_TRUE(contains(runtime_error_of([&] { h5::open_file(text); }),
                       "cannot open '" + text + "' as an HDF5 file"));
  EXPECT_TRUE(contains(runtime_error_of([&] { h5::create_file(dir.file("no/dir/x.h5")); }),
                       "cannot create HDF5 file"));
}

TEST(io_H5File, CloseFileFlushesSoTheFileCanBeReopened) {
  ScratchDir dir;
  const std::string path = dir.file("c.h5");
  H5::H5File f = h5::create_file(path);
  h5::write_string_attribute(f, "program", "phigamma");
  h5::close_file(f);
  const H5::H5File g = h5::open_file(path);
  EXPECT_EQ(h5::read_string_attribute(g, "program"), "phigamma");
}

}  // namespace
}  // namespace phigamma
