// Tests of src/io/packing_io: bit-exact round trips, the stored layout, and every validation error.
#include "io/packing_io.hpp"

#include <filesystem>
#include <functional>

#include <gtest/gtest.h>

#include "io/h5_util.hpp"
#include "io/scratch.hpp"
#include "support/random_states.hpp"

namespace phigamma {
namespace {

namespace fs = std::filesystem;
using test::contains;
using test::runtime_error_of;
using test::ScratchDir;

/// A random packing with every scalar away from its default, so a dropped field shows.
Packing sample(int N, double R) {
  Packing p = test::random_state(N, R, 0.83, 0.137, 2024);
  p.epsilon = 2.5;
  p.box.gamma = -0.3141592653589793;
  return p;
}

void expect_identical(const Packing& a, const Packing& b) {
  EXPECT_EQ(a.shape, b.shape);
  EXPECT_EQ(a.aspect_ratio, b.aspect_ratio);
  EXPECT_EQ(a.epsilon, b.epsilon);
  EXPECT_EQ(a.box.L, b.box.L);
  EXPECT_EQ(a.box.gamma, b.box.gamma);
  EXPECT_EQ(a.sigma, b.sigma);
  EXPECT_EQ(a.half_length, b.half_length);
  ASSERT_EQ(a.q.size(), b.q.size());
  EXPECT_EQ(a.q, b.q);
}

/// A packing file in a scratch directory, and a way to damage it for the error tests.
class io_PackingFile : public ::testing::Test {
 protected:
  ScratchDir dir;
  std::string path = dir.file("packing.h5");
  Provenance prov{"phigamma test", "{}", 7};

  void SetUp() override { write_packing_file(path, sample(6, 1.5), prov); }
  /// Apply `edit` to the /packing group of the file, opened for writing.
  void damage(const std::function<void(H5::Group&)>& edit) {
    H5::H5File file(path, H5F_ACC_RDWR);
    H5::Group g = file.openGroup("/packing");
    edit(g);
  }
  std::string read_error() {
    return runtime_error_of([&] { read_packing_file(path); });
  }
};

TEST(io_PackingRoundTrip, DisksAreBitExact) {
  ScratchDir dir;
  const Packing p = sample(8, 1.0);
  ASSERT_EQ(p.shape, Shape::disk);
  write_packing_file(dir.file("d.h5"), p, {});
  expect_identical(read_packing_file(dir.file("d.h5")), p);
}

TEST(io_PackingRoundTrip, CirculoLinesAreBitExactIncludingAngles) {
  ScratchDir dir;
  const Packing p = sample(10, 2.0);
  ASSERT_EQ(p.shape, Shape::circulo_line);
  ASSERT_NE(p.theta(3), 0.0);
  write_packing_file(dir.file("c.h5"), p, {});
  expect_identical(read_packing_file(dir.file("c.h5")), p);
  EXPECT_EQ(dir.n_entries(), 1);  // no temporary file left behind
}

TEST(io_PackingRoundTrip, AnyGroupCanHoldAPacking) {
  ScratchDir dir;
  const Packing before = sample(6, 1.3), after = sample(6, 1.0);
  {
    H5::H5File file = h5::create_file(dir.file("f.h5"));
    write_packing(h5::require_group(file, "/events/states/0/before"), before);
    write_packing(h5::require_group(file, "/events/states/0/after"), after);
  }
  expect_identical(read_packing_file(dir.file("f.h5"), "/events/states/0/before"), before);
  expect_identical(read_packing_file(dir.file("f.h5"), "/events/states/0/after"), after);
}

TEST_F(io_PackingFile, LayoutFollowsFormatsMd) {
  const Packing p = sample(6, 1.5);
  const H5::H5File file = h5::open_file(path);
  const H5::Group g = h5::open_group(file, "/packing");
  const H5::Attribute n = g.openAttribute("N");
  EXPECT_EQ(n.getTypeClass(), H5T_INTEGER);
  EXPECT_EQ(n.getIntType().getSize(), 8u);
  EXPECT_EQ(h5::read_int64_attribute(g, "N"), 6);
  EXPECT_EQ(h5::read_string_attribute(g, "shape"), "circulo-line");
  EXPECT_TRUE(g.openAttribute("shape").getStrType().isVariableStr());
  for (const char* a : {"aspect_ratio", "L", "gamma", "epsilon", "phi"}) {
    EXPECT_EQ(g.openAttribute(a).getFloatType().getSize(), 8u) << a;
  }
  EXPECT_EQ(h5::read_double_attribute(g, "phi"), packing_fraction(p));
  EXPECT_EQ(h5::read_double_attribute(g, "gamma"), p.box.gamma);
  const Eigen::VectorXd x = h5::read_double_dataset(g, "x");
  const Eigen::VectorXd th = h5::read_double_dataset(g, "theta");
  EXPECT_EQ(x[4], p.centre(4).x());
  EXPECT_EQ(th[4], p.theta(4));
  EXPECT_EQ(h5::read_double_dataset(g, "half_length"), p.half_length);
}

TEST(io_PackingLayout, DisksStoreZeroAnglesAndHalfLengths) {
  ScratchDir dir;
  write_packing_file(dir.file("d.h5"), sample(4, 1.0), {});
  const H5::H5File file = h5::open_file(dir.file("d.h5"));
  const H5::Group g = h5::open_group(file, "/packing");
  EXPECT_EQ(h5::read_string_attribute(g, "shape"), "disk");
  EXPECT_EQ(h5::read_double_attribute(g, "aspect_ratio"), 1.0);
  EXPECT_TRUE(h5::read_double_dataset(g, "theta").isZero(0.0));
  EXPECT_TRUE(h5::read_double_dataset(g, "half_length").isZero(0.0));
}

TEST_F(io_PackingFile, ProvenanceIsOnTheRootGroup) {
  const H5::H5File file = h5::open_file(path);
  for (const char* a : {"program", "version", "git_hash", "build_type", "command_line",
                        "configuration", "date", "seed"}) {
    EXPECT_TRUE(h5::has_attribute(file, a)) << a;
  }
  EXPECT_EQ(h5::read_string_attribute(file, "program"), "phigamma");
  EXPECT_EQ(h5::read_string_attribute(file, "command_line"), "phigamma test");
  EXPECT_EQ(h5::read_int64_attribute(file, "seed"), 7);
}

TEST(io_PackingErrors, MissingFile) {
  ScratchDir dir;
  const std::string path = dir.file("absent.h5");
  EXPECT_TRUE(contains(runtime_error_of([&] { read_packing_file(path); }),
                       "cannot open '" + path + "': no such file"));
}

TEST(io_PackingErrors, TextFileIsNotHdf5) {
  ScratchDir dir;
  const std::string path = dir.file("packing.txt");
  test::write_text(path, "x y theta\n0 0 0\n");
  EXPECT_TRUE(contains(runtime_error_of([&] { read_packing_file(path); }),
                       "cannot open '" + path + "' as an HDF5 file"));
}

TEST(io_PackingErrors, MissingGroup) {
  ScratchDir dir;
  const std::string path = dir.file("empty.h5");
  { h5::require_group(h5::create_file(path), "/other"); }
  EXPECT_TRUE(contains(runtime_error_of([&] { read_packing_file(path); }),
                       "no group '/packing' in '" + path + "'"));
}

TEST_F(io_PackingFile, ReadsBackBeforeDamage) { EXPECT_EQ(read_packing_file(path).N(), 6); }

TEST_F(io_PackingFile, MissingAttribute) {
  damage([](H5::Group& g) { g.removeAttr("gamma"); });
  const std::string msg = read_error();
  EXPECT_TRUE(contains(msg, "no attribute 'gamma' on /packing of '" + path + "'"));
}

TEST_F(io_PackingFile, PhiIsDerivedAndMayBeAbsent) {
  damage([](H5::Group& g) { g.removeAttr("phi"); });
  EXPECT_EQ(read_packing_file(path).N(), 6);
}

TEST_F(io_PackingFile, MissingDataset) {
  damage([](H5::Group& g) { g.unlink("theta"); });
  EXPECT_TRUE(contains(read_error(), "no dataset 'theta' in /packing of '" + path + "'"));
}

TEST_F(io_PackingFile, DatasetOfWrongLength) {
  damage([](H5::Group& g) { h5::write_double_dataset(g, "x", Eigen::VectorXd::Zero(5)); });
  EXPECT_TRUE(contains(read_error(),
                       "dataset 'x' in /packing of '" + path + "' has length 5, expected N = 6"));
}

TEST_F(io_PackingFile, InvalidShapeString) {
  damage([](H5::Group& g) { h5::write_string_attribute(g, "shape", "spherocylinder"); });
  const std::string msg = read_error();
  EXPECT_TRUE(contains(msg, "attribute 'shape' on /packing of '" + path + "'"));
  EXPECT_TRUE(contains(msg, "unknown shape 'spherocylinder'"));
}

TEST_F(io_PackingFile, ShapeMustAgreeWithAspectRatio) {
  damage([](H5::Group& g) { h5::write_string_attribute(g, "shape", "disk"); });
  const std::string msg = read_error();
  EXPECT_TRUE(contains(msg, "invalid packing in /packing of '" + path + "'"));
  EXPECT_TRUE(contains(msg, "disagree"));
}

TEST_F(io_PackingFile, OddN) {
  damage([](H5::Group& g) {
    h5::write_int64_attribute(g, "N", 5);
    for (const char* d : {"x", "y", "theta", "sigma", "half_length"}) {
      Eigen::VectorXd v = h5::read_double_dataset(g, d);
      h5::write_double_dataset(g, d, Eigen::VectorXd(v.head(5)));
    }
  });
  const std::string msg = read_error();
  EXPECT_TRUE(contains(msg, "invalid packing in /packing"));
  EXPECT_TRUE(contains(msg, "N must be even"));
}

TEST_F(io_PackingFile, NStoredAsFloatIsRefused) {
  damage([](H5::Group& g) { h5::write_double_attribute(g, "N", 6.0); });
  EXPECT_TRUE(contains(read_error(), "attribute 'N' on /packing"));
  EXPECT_TRUE(contains(read_error(), "expected integers"));
}

TEST_F(io_PackingFile, NStoredAsInt32IsAccepted) {
  damage([](H5::Group& g) {
    g.removeAttr("N");
    const int n = 6;
    g.createAttribute("N", H5::PredType::STD_I32LE, H5::DataSpace(H5S_SCALAR))
        .write(H5::PredType::NATIVE_INT, &n);
  });
  EXPECT_EQ(read_packing_file(path).N(), 6);
}

TEST_F(io_PackingFile, StringAttributeForANumberIsRefused) {
  damage([](H5::Group& g) { h5::write_string_attribute(g, "L", "12.5"); });
  EXPECT_TRUE(contains(read_error(), "attribute 'L' on /packing"));
}

TEST_F(io_PackingFile, FixedLengthShapeStringIsAccepted) {
  damage([](H5::Group& g) {
    g.removeAttr("shape");
    // As numpy's np.bytes_("circulo-line") is stored by h5py: fixed length, NUL padded, ASCII.
    H5::StrType t(H5::PredType::C_S1, 12);
    t.setStrpad(H5T_STR_NULLPAD);
    g.createAttribute("shape", t, H5::DataSpace(H5S_SCALAR)).write(t, "circulo-line");
  });
  const Packing p = read_packing_file(path);
  EXPECT_EQ(p.shape, Shape::circulo_line);
  expect_identical(p, sample(6, 1.5));
}

// Input out of the ranges the program works in: one error, not a wrong number (|gamma| ~ 2^31
// overflowed the lattice shifts) or a search over millions of images (a box of side 1e-3).
TEST_F(io_PackingFile, StrainBoxOrPositionsOutOfRangeAreRefused) {
  damage([](H5::Group& g) { h5::write_double_attribute(g, "gamma", 2147483647.0); });
  EXPECT_TRUE(contains(read_error(), "|gamma| must be <= 1e6"));
  damage([](H5::Group& g) {
    h5::write_double_attribute(g, "gamma", 0.25);
    h5::write_double_attribute(g, "L", 1e-3);
  });
  EXPECT_TRUE(contains(read_error(), "the box is too small for its particles"));
  damage([](H5::Group& g) {
    h5::write_double_attribute(g, "L", 5.0);
    Eigen::VectorXd x = h5::read_double_dataset(g, "x");
    x[1] = 1e300;
    h5::write_double_dataset(g, "x", x);
  });
  EXPECT_TRUE(contains(read_error(), "positions must lie within 1e6 L"));
}

TEST_F(io_PackingFile, NonFiniteCoordinateIsRefused) {
  damage([](H5::Group& g) {
    Eigen::VectorXd y = h5::read_double_dataset(g, "y");
    y[2] = std::numeric_limits<double>::quiet_NaN();
    h5::write_double_dataset(g, "y", y);
  });
  EXPECT_TRUE(contains(read_error(), "coordinates must be finite"));
}

TEST(io_PackingWrite, InvalidPackingIsRefusedAndLeavesNoFile) {
  ScratchDir dir;
  Packing p = sample(6, 1.5);
  p.sigma[0] = -1.0;
  EXPECT_THROW(write_packing_file(dir.file("bad.h5"), p, {}), std::invalid_argument);
  EXPECT_EQ(dir.n_entries(), 0);
}

TEST(io_PackingWrite, FailedWriteKeepsThePreviousFile) {
  ScratchDir dir;
  const std::string path = dir.file("p.h5");
  write_packing_file(path, sample(6, 1.5), {});
  Packing bad = sample(8, 1.0);
  bad.box.L = -3;
  EXPECT_THROW(write_packing_file(path, bad, {}), std::invalid_argument);
  EXPECT_EQ(read_packing_file(path).N(), 6);
  EXPECT_EQ(dir.n_entries(), 1);
}

TEST(io_PackingWrite, MissingDirectoryIsReported) {
  ScratchDir dir;
  EXPECT_TRUE(contains(
      runtime_error_of([&] { write_packing_file(dir.file("no/dir/p.h5"), sample(4, 1.0), {}); }),
      "does not exist"));
}

}  // namespace
}  // namespace phigamma
