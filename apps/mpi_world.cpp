#include "mpi_world.hpp"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#ifdef PHIGAMMA_HAVE_MPI
#include <mpi.h>
#endif

namespace phigamma::app {
namespace {
bool launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}
}  // namespace

MpiWorld::MpiWorld() {
  if (!launched_by_mpi()) return;
#ifdef PHIGAMMA_HAVE_MPI
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &m_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &m_size);
  m_active = true;
#else
  throw std::runtime_error("started by an MPI launcher, but this phigamma was built without MPI");
#endif
}

MpiWorld::~MpiWorld() {
#ifdef PHIGAMMA_HAVE_MPI
  if (m_active) MPI_Finalize();
#endif
}

void MpiWorld::barrier() const {
#ifdef PHIGAMMA_HAVE_MPI
  if (m_active) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

long MpiWorld::sum(long v) const {
#ifdef PHIGAMMA_HAVE_MPI
  long out = v;
  if (m_active) MPI_Allreduce(&v, &out, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
  return out;
#else
  return v;
#endif
}

void MpiWorld::abort(const std::string& message) const {
  std::fprintf(stderr, "error: %s%s\n", m_size > 1 ? ("rank " + std::to_string(m_rank) + ": ").c_str() : "",
               message.c_str());
  std::fflush(stderr);
#ifdef PHIGAMMA_HAVE_MPI
  if (m_active) MPI_Abort(MPI_COMM_WORLD, 1);
#endif
  std::exit(1);
}

}  // namespace phigamma::app
