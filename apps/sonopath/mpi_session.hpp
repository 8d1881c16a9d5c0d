#pragma once
// The campaign's MPI (Open MPI from Debian): started only when a launcher (mpirun, srun) started this
// process, so that a plain `sonopath campaign` runs in one process without an MPI runtime. Only the main
// thread calls MPI (MPI_THREAD_FUNNELED): the episodes' threads never do.

#include <string>
#include <vector>

namespace sonopath::apps {

class MpiSession {
 public:
  MpiSession();  // MPI_Init_thread when launched by an MPI launcher; otherwise rank 0 of 1
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // Every rank's `text`, in rank order, on rank 0 (empty elsewhere).
  std::vector<std::string> gather(const std::string& text) const;
  // Ends every rank of a run that cannot go on (one rank's error would leave the others waiting in gather).
  [[noreturn]] void abort(int code) const;

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
};

}  // namespace sonopath::apps
