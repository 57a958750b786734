// Issue 6, acceptance 4 (informative, not a test): seeds per hour of `phigamma ensemble` and its
// speed-up from 1 to 2 threads and from 1 to 2 MPI ranks, measured in one run on the same seeds.
// Usage: bench_ensemble N R N_SEEDS [SEED_FIRST=1] [P_MAX=1e-2]. Runs the phigamma binary of this
// build three times with --fresh in a temporary directory: --threads 1; --threads 2; and (if mpirun
// was found at configure time) mpirun -n 2 --threads 1. Each time is the whole command (jamming,
// compression, files, statistics). Load on the machine distorts the ratios: run it alone.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

using Clock = std::chrono::steady_clock;

double timed(const std::string& command) {
  const auto t0 = Clock::now();
  const int rc = std::system(command.c_str());
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (rc != 0) {
    std::fprintf(stderr, "error: '%s' failed (status %d)\n", command.c_str(), rc);
    std::exit(1);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: bench_ensemble N R N_SEEDS [SEED_FIRST=1] [P_MAX=1e-2]\n");
    return 2;
  }
  const int N = std::atoi(argv[1]);
  const double R = std::atof(argv[2]);
  const int n_seeds = std::atoi(argv[3]);
  const long first = argc > 4 ? std::atol(argv[4]) : 1;
  const double P_max = argc > 5 ? std::atof(argv[5]) : 1e-2;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("phigamma-bench-ensemble-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string cfg = (dir / "bench.json").string();
  std::ofstream(cfg) << "{\"name\": \"bench\", \"N\": " << N << ", \"R\": " << R << ", \"seed_first\": " << first
                     << ", \"n_seeds\": " << n_seeds << ", \"P_max\": " << P_max << "}\n";
  const std::string bin = std::string("'") + PHIGAMMA_BIN + "' ensemble '" + cfg + "' --fresh";
  const std::string quiet = " > /dev/null 2>&1";
  auto out = [&](const char* name) { return " -o '" + (dir / name).string() + "'"; };
  std::printf("phigamma ensemble: N = %d, R = %g, seeds %ld..%ld, P0 = 1e-7 to P_max = %g\n", N, R, first,
              first + n_seeds - 1, P_max);
  const double t1 = timed(bin + out("t1.h5") + " --threads 1" + quiet);
  std::printf("  1 thread : %8.1f s  %8.1f seeds/hour\n", t1, 3600.0 * n_seeds / t1);
  const double t2 = timed(bin + out("t2.h5") + " --threads 2" + quiet);
  std::printf("  2 threads: %8.1f s  %8.1f seeds/hour  speed-up %.2f\n", t2, 3600.0 * n_seeds / t2, t1 / t2);
  const std::string mpirun = PHIGAMMA_MPIRUN;
  if (!mpirun.empty()) {
    const std::string env = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ";
    const double tm = timed(env + "'" + mpirun + "' -n 2 --oversubscribe " + bin + out("m2.h5") + " --threads 1" + quiet);
    std::printf("  2 ranks  : %8.1f s  %8.1f seeds/hour  speed-up %.2f\n", tm, 3600.0 * n_seeds / tm, t1 / tm);
  } else {
    std::printf("  2 ranks  : not measured (no mpirun at configure time)\n");
  }
  std::filesystem::remove_all(dir);
  return 0;
}
