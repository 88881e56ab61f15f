// The MPI environment. MPI is initialised only when the process was started by mpirun/mpiexec
// (Open MPI's OMPI_COMM_WORLD_SIZE or PMIx variables are set) or when a tool asks for it, so a
// plain serial run never pays for, or depends on, MPI start-up.
#pragma once

namespace idem::mpi {

// True when the launcher environment says this process is one of several MPI ranks.
bool launched_by_mpirun();

class Environment {
 public:
  // Initialises MPI (thread level FUNNELED) if `force` or launched_by_mpirun().
  explicit Environment(bool force = false);
  ~Environment();
  Environment(const Environment&) = delete;
  Environment& operator=(const Environment&) = delete;

  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Ends every rank (a fatal error on one rank that the others cannot reach).
  [[noreturn]] void abort(int code) const;

 private:
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace idem::mpi
