#ifndef ZDEPTH_SRC_DISTRIBUTED_COMMUNICATOR_H_
#define ZDEPTH_SRC_DISTRIBUTED_COMMUNICATOR_H_

// The processes of a data-parallel training job (issue 14): MPI_COMM_WORLD when the program
// was started by mpirun (or another MPI launcher) and the build has MPI (ZDEPTH_HAVE_MPI),
// else one process on its own, for which every collective is the identity.
//
// Every collective is non-blocking underneath and waited for with a deadline: if a rank
// dies, the others do not hang in a collective. They stop the job with MPI_Abort and a
// message naming the operation and the rank that waited, after timeout_seconds.
// (OpenMPI's mpirun also ends the job itself when a rank exits abnormally.) MPI errors are
// returned, not fatal, so they are reported the same way.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace zdepth::dist {

class Communicator {
 public:
  // The job's communicator: initialises MPI on first use if launched by mpirun (detected by
  // the launcher's environment: OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK), with
  // MPI_THREAD_FUNNELED (only the main thread calls MPI). Finalised at exit.
  static Communicator& World();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }
  bool root() const { return rank_ == 0; }

  // Seconds a collective may wait before the job is aborted (default 600).
  void set_timeout_seconds(double seconds) { timeout_seconds_ = seconds; }
  double timeout_seconds() const { return timeout_seconds_; }

  // From rank root to all.
  void Broadcast(void* data, std::size_t bytes, int root = 0, const char* what = "broadcast");
  void Broadcast(std::string* text, int root = 0, const char* what = "broadcast");
  // Element-wise sums over the ranks, in place.
  void AllreduceSum(double* values, int count, const char* what = "allreduce");
  // true on every rank if it is true on any.
  bool Any(bool flag, const char* what = "allreduce");

  // A non-blocking in-place float sum; Wait completes it.
  struct Request {
    void* handle = nullptr;  // MPI_Request, opaque here
  };
  Request StartAllreduceSum(float* values, std::size_t count);
  void Wait(std::vector<Request>* requests, const char* what);
  // Lets pending requests progress (OpenMPI advances a non-blocking collective only inside
  // MPI calls): one MPI_Test each, which completes none of them for the caller.
  void Progress(std::vector<Request>* requests);

  // Ends every process of the job with `code` after printing message (all ranks' stderr).
  [[noreturn]] void Abort(const std::string& message, int code = 1);

  ~Communicator();

 private:
  Communicator();
  void Check(int mpi_code, const char* what);
  void WaitOne(void* request, const char* what);

  int rank_ = 0, size_ = 1;
  bool initialised_mpi_ = false;
  double timeout_seconds_ = 600.0;
};

}  // namespace zdepth::dist

#endif  // ZDEPTH_SRC_DISTRIBUTED_COMMUNICATOR_H_
