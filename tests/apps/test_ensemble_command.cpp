// `phigamma ensemble` as a user runs it (issue 6, acceptance 1 and 2): serial, threaded and
// `mpirun -n 2` runs of one ensemble (N = 16, 8 seeds) give identical per-seed results, a run
// killed with SIGKILL and resumed gives the same file as an uninterrupted run, G_f + G_r = G at
// every recorded pressure, and bad input gives one error line.
#include <signal.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "io/ensemble_io.hpp"
#include "io/h5_util.hpp"

namespace phigamma {
namespace {

namespace fs = std::filesystem;

const std::string kBin = PHIGAMMA_BIN;
const std::string kConfig = ENSEMBLE_CONFIG;
const std::string kDir = ENSEMBLE_DIR;
const std::string kReference = kDir + "/serial.h5";

/// A child process running phigamma with stdout / stderr in files.
struct Child {
  pid_t pid = -1;
  std::string out, err;
};

Child spawn(const std::vector<std::string>& args, const std::string& stem) {
  Child c{-1, stem + ".out", stem + ".err"};
  c.pid = ::fork();
  if (c.pid == 0) {
    const int o = ::open(c.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(c.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(o, 1);
    ::dup2(e, 2);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return c;
}

int wait_for(const Child& c) {
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh directory for one test.
std::string test_dir() {
  const std::string d = kDir + "/" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// Bitwise equality, NaN equal to NaN.
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same(const std::vector<double>& a, const std::vector<double>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same(a[i], b[i])) << what << "[" << i << "]: " << a[i] << " vs " << b[i];
}

/// Every per-seed result of two ensemble files is identical, and so are their statistics.
void expect_same_ensemble(const std::string& a_path, const std::string& b_path) {
  const std::vector<SeedResult> a = read_ensemble_seeds(a_path), b = read_ensemble_seeds(b_path);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t s = 0; s < a.size(); ++s) {
    const SeedResult& x = a[s];
    const SeedResult& y = b[s];
    const std::string tag = "seed " + std::to_string(x.seed);
    ASSERT_EQ(x.seed, y.seed);
    EXPECT_EQ(x.started, y.started) << tag;
    EXPECT_EQ(x.completed, y.completed) << tag;
    EXPECT_EQ(x.message, y.message) << tag;
    EXPECT_TRUE(same(x.phi0, y.phi0)) << tag;
    expect_same(x.G, y.G, tag + " G");
    expect_same(x.G_nonaffine, y.G_nonaffine, tag + " G_nonaffine");
    expect_same(x.G_f, y.G_f, tag + " G_f");
    expect_same(x.G_r, y.G_r, tag + " G_r");
    expect_same(x.eta, y.eta, tag + " eta");
    EXPECT_EQ(x.family, y.family) << tag;
    EXPECT_EQ(x.klass, y.klass) << tag;
    ASSERT_EQ(x.path.families.size(), y.path.families.size()) << tag;
    for (std::size_t f = 0; f < x.path.families.size(); ++f) {
      const FamilyRecord& p = x.path.families[f];
      const FamilyRecord& q = y.path.families[f];
      EXPECT_EQ(p.signature, q.signature) << tag << " family " << f;
      EXPECT_EQ(p.klass, q.klass) << tag << " family " << f;
      expect_same({p.G0, p.eta, p.G0_na, p.eta_na, p.curvature}, {q.G0, q.eta, q.G0_na, q.eta_na, q.curvature},
                  tag + " family fits");
      ASSERT_EQ(p.samples.size(), q.samples.size()) << tag << " family " << f;
      for (std::size_t i = 0; i < p.samples.size(); ++i) {
        const Sample& u = p.samples[i];
        const Sample& v = q.samples[i];
        expect_same({u.phi, u.P, u.U, u.Sigma, u.G, u.G_affine, u.G_nonaffine},
                    {v.phi, v.P, v.U, v.Sigma, v.G, v.G_affine, v.G_nonaffine}, tag + " sample");
      }
    }
    ASSERT_EQ(x.path.events.size(), y.path.events.size()) << tag;
    for (std::size_t e = 0; e < x.path.events.size(); ++e) {
      const EventRecord& p = x.path.events[e];
      const EventRecord& q = y.path.events[e];
      EXPECT_EQ(p.kind, q.kind) << tag << " event " << e;
      EXPECT_EQ(p.point, q.point) << tag << " event " << e;
      expect_same({p.phi, p.P, p.dU, p.dG, p.P_after}, {q.phi, q.P, q.dU, q.dG, q.P_after}, tag + " event");
    }
  }
  const H5::H5File fa = h5::open_file(a_path), fb = h5::open_file(b_path);
  for (const char* d : {"G", "G_err", "G_nonaffine", "G_f", "G_r", "p_up", "p_upward_curvature", "families/eta",
                        "events/dG"}) {
    const Eigen::VectorXd u = h5::read_double_dataset(fa, std::string("statistics/") + d);
    const Eigen::VectorXd v = h5::read_double_dataset(fb, std::string("statistics/") + d);
    expect_same({u.data(), u.data() + u.size()}, {v.data(), v.data() + v.size()}, d);
  }
}

int run_to_end(const std::vector<std::string>& args, const std::string& stem) { return wait_for(spawn(args, stem)); }

TEST(EnsembleCommand, ReferenceRunIsComplete) {
  ASSERT_TRUE(fs::exists(kReference)) << "the fixture apps.ensemble_serial_reference did not write " << kReference;
  const std::vector<SeedResult> seeds = read_ensemble_seeds(kReference);
  ASSERT_EQ(seeds.size(), 8u);
  int started = 0, completed = 0, events = 0;
  for (const SeedResult& r : seeds) {
    started += r.started;
    completed += r.completed;
    events += static_cast<int>(r.path.events.size());
  }
  // Every seed reaches P_max (seed 4's compression stalled before the soft-mode slides of
  // src/minimize/slides.cpp; a seed without a start packing is in the statistics tests).
  EXPECT_EQ(started, 8);
  EXPECT_EQ(completed, 8);
  EXPECT_GT(events, 10);  // the comparisons below cover network changes
  // The finished seeds are kept next to the ensemble file.
  for (const SeedResult& r : seeds) EXPECT_TRUE(fs::exists(seed_file_path(kReference + ".seeds", r.seed)));
}

TEST(EnsembleCommand, FamilyPlusRearrangementIsTheModulusAtEveryPressure) {
  const std::vector<SeedResult> seeds = read_ensemble_seeds(kReference);
  int checked = 0;
  for (const SeedResult& r : seeds) {
    for (std::size_t k = 0; k < r.G.size(); ++k) {
      if (!std::isfinite(r.G[k])) continue;
      ++checked;
      EXPECT_NEAR(r.G_f[k] + r.G_r[k], r.G[k], 1e-15 * std::max(1.0, std::abs(r.G[k]))) << "seed " << r.seed;
    }
    if (r.started) EXPECT_EQ(r.G_r[0], 0.0) << "G_r starts at 0 (seed " << r.seed << ")";
  }
  EXPECT_EQ(checked, 8 * 13);  // every started seed has a value at every grid pressure
  const H5::H5File f = h5::open_file(kReference);
  const Eigen::VectorXd G = h5::read_double_dataset(f, "statistics/G");
  const Eigen::VectorXd Gf = h5::read_double_dataset(f, "statistics/G_f");
  const Eigen::VectorXd Gr = h5::read_double_dataset(f, "statistics/G_r");
  for (int k = 0; k < G.size(); ++k) EXPECT_NEAR(Gf[k] + Gr[k], G[k], 1e-14 * std::abs(G[k]));
}

TEST(EnsembleCommand, ThreadedRunMatchesSerial) {
  const std::string d = test_dir();
  ASSERT_EQ(run_to_end({kBin, "ensemble", kConfig, "-o", d + "/threads.h5", "--threads", "2"}, d + "/run"), 0)
      << slurp(d + "/run.err");
  expect_same_ensemble(kReference, d + "/threads.h5");
}

TEST(EnsembleCommand, MpiRunWithTwoRanksMatchesSerial) {
  if (std::string(MPIRUN).empty() || !MPI_BUILT) GTEST_SKIP() << "no mpirun, or phigamma built without MPI";
  const std::string d = test_dir();
  // As root (CI), Open MPI needs these; --oversubscribe allows 2 ranks on a busy 2-core machine.
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const int rc = run_to_end({MPIRUN, "-n", "2", "--oversubscribe", kBin, "ensemble", kConfig, "-o", d + "/mpi.h5",
                             "--threads", "1"},
                            d + "/run");
  ASSERT_EQ(rc, 0) << slurp(d + "/run.err");
  expect_same_ensemble(kReference, d + "/mpi.h5");
  const H5::H5File f = h5::open_file(d + "/mpi.h5");
  EXPECT_NE(h5::read_string_attribute(f, "configuration").find("\"ranks\":2"), std::string::npos);
}

TEST(EnsembleCommand, KilledRunResumesToTheSameFile) {
  const std::string d = test_dir();
  const std::string out = d + "/killed.h5";
  const std::vector<std::string> args = {kBin, "ensemble", kConfig, "-o", out, "--threads", "1"};
  const Child c = spawn(args, d + "/first");
  // Kill it (SIGKILL: no clean-up) once two seeds are saved.
  auto saved = [&]() {
    int n = 0;
    if (fs::exists(out + ".seeds")) {
      for (const auto& e : fs::directory_iterator(out + ".seeds")) n += e.path().extension() == ".h5" ? 1 : 0;
    }
    return n;
  };
  const auto t0 = std::chrono::steady_clock::now();
  while (saved() < 2 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(300)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(c.pid, SIGKILL);
  EXPECT_EQ(wait_for(c), 128 + SIGKILL);
  const int before = saved();
  ASSERT_GE(before, 2);
  ASSERT_LT(before, 8) << "the run finished before it could be killed";
  EXPECT_FALSE(fs::exists(out));
  ASSERT_EQ(run_to_end(args, d + "/second"), 0) << slurp(d + "/second.err");
  EXPECT_NE(slurp(d + "/second.err").find("resuming, " + std::to_string(before) + " of 8 seeds done"), std::string::npos)
      << slurp(d + "/second.err");
  expect_same_ensemble(kReference, out);
  // No temporary file of the killed run is left.
  for (const auto& e : fs::directory_iterator(out + ".seeds")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
}

TEST(EnsembleCommand, SeedsOfAnotherConfigurationAreRefused) {
  const std::string d = test_dir();
  fs::create_directories(d + "/other.h5.seeds");
  fs::copy_file(seed_file_path(kReference + ".seeds", 1), seed_file_path(d + "/other.h5.seeds", 1));
  std::ofstream(d + "/other.json") << R"({"N": 16, "R": 1.5, "n_seeds": 2, "P_max": 1e-4, "n_pressures": 13})";
  ASSERT_EQ(run_to_end({kBin, "ensemble", d + "/other.json", "-o", d + "/other.h5"}, d + "/run"), 1);
  const std::string err = slurp(d + "/run.err");
  EXPECT_EQ(err.rfind("error: seed file", 0), 0u) << err;
  EXPECT_NE(err.find("--fresh"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d + "/other.h5"));
}

TEST(EnsembleCommand, BadConfigGivesOneErrorLine) {
  const std::string d = test_dir();
  const std::pair<const char*, const char*> cases[] = {
      {R"({"N": 16, "seeds": 4})", "unknown key 'seeds'"},
      {R"({"N": 15})", "N must be even"},
      {R"({"P0": 1e-2, "P_max": 1e-3})", "need 0 < P0 < P_max"},
      {R"({"n_seeds": "many"})", "'n_seeds' must be an integer"},
      {R"({"N": 16.5})", "'N' must be an integer"},
      {R"({"n_seeds": 1e12})", "'n_seeds' must be an integer"},
      {R"({"n_seeds": 10000000000})", "'n_seeds' is out of range"},
      {R"({"seed_first": -1})", "'seed_first' is out of range"},
      {R"({"P0": "small"})", "'P0' has the wrong type"},
      {R"({"N": 16)", "not valid JSON"},
  };
  int i = 0;
  for (const auto& [json, message] : cases) {
    const std::string cfg = d + "/bad" + std::to_string(i++) + ".json";
    std::ofstream(cfg) << json;
    ASSERT_EQ(run_to_end({kBin, "ensemble", cfg, "-o", d + "/bad.h5"}, d + "/run"), 1) << json;
    const std::string err = slurp(d + "/run.err");
    EXPECT_EQ(err.rfind("error: ", 0), 0u) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find(message), std::string::npos) << err;
  }
  EXPECT_FALSE(fs::exists(d + "/bad.h5"));
  ASSERT_EQ(run_to_end({kBin, "ensemble", d + "/missing.json"}, d + "/run"), 1);
  EXPECT_EQ(slurp(d + "/run.err").rfind("error: cannot open ensemble config", 0), 0u);
}

}  // namespace
}  // namespace phigamma
