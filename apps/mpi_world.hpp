// Optional MPI for `phigamma ensemble`: active only in a process started by an MPI launcher
// (mpirun), so that every other use of the program runs without touching MPI.
#pragma once

#include <string>

namespace phigamma::app {

class MpiWorld {
 public:
  /// Initialises MPI if the environment shows an MPI launcher (OMPI_COMM_WORLD_SIZE, PMI_SIZE or
  /// PMIX_RANK); throws std::runtime_error if it does but the program was built without MPI.
  MpiWorld();
  ~MpiWorld();
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const { return m_rank; }
  int size() const { return m_size; }
  bool root() const { return m_rank == 0; }
  void barrier() const;
  long sum(long v) const;  ///< over all ranks
  /// Print "error: message" and end every rank with exit code 1 (a failed rank must not leave
  /// the others waiting in a barrier).
  [[noreturn]] void abort(const std::string& message) const;

 private:
  bool m_active = false;
  int m_rank = 0, m_size = 1;
};

}  // namespace phigamma::app
