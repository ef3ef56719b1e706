#include "src/distributed/communicator.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

#ifdef ZDEPTH_HAVE_MPI
#include <mpi.h>
#endif

namespace zdepth::dist {

namespace {
bool LaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}
}  // namespace

Communicator& Communicator::World() {
  static Communicator world;
  return world;
}

Communicator::Communicator() {
  if (!LaunchedByMpi()) return;
#ifdef ZDEPTH_HAVE_MPI
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    std::fprintf(stderr, "error: MPI_Init_thread failed\n");
    std::exit(1);
  }
  initialised_mpi_ = true;
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#else
  std::fprintf(stderr,
               "error: started by an MPI launcher, but this build has no MPI (configure with ZDEPTH_MPI=ON and "
               "libopenmpi-dev installed)\n");
  std::exit(1);
#endif
}

Communicator::~Communicator() {
#ifdef ZDEPTH_HAVE_MPI
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (initialised_mpi_ && !finalized) MPI_Finalize();
#endif
}

void Communicator::Abort(const std::string& message, int code) {
  std::fprintf(stderr, "rank %d of %d: error: %s\n", rank_, size_, message.c_str());
  std::fflush(stderr);
#ifdef ZDEPTH_HAVE_MPI
  if (initialised_mpi_) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

void Communicator::Check(int mpi_code, const char* what) {
#ifdef ZDEPTH_HAVE_MPI
  if (mpi_code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(mpi_code, text, &length);
  Abort(std::string(what) + " failed: " + std::string(text, length));
#else
  (void)mpi_code;
  (void)what;
#endif
}

#ifdef ZDEPTH_HAVE_MPI
void Communicator::WaitOne(void* request, const char* what) {
  MPI_Request* r = static_cast<MPI_Request*>(request);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds_);
  for (int spins = 0;; ++spins) {
    int done = 0;
    Check(MPI_Test(r, &done, MPI_STATUS_IGNORE), what);
    if (done) return;
    if (std::chrono::steady_clock::now() > deadline)
      Abort(std::string(what) + " did not complete within " + std::to_string(timeout_seconds_) +
            " s (--mpi_timeout_s): another rank has stopped or died; the job ends. Resume from the last checkpoint "
            "with --resume");
    // Spin briefly (a collective that is nearly done), then yield the core to the other ranks.
    if (spins > 1000) std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
}
#else
void Communicator::WaitOne(void*, const char*) {}
#endif

void Communicator::Broadcast(void* data, std::size_t bytes, int root, const char* what) {
  if (!distributed() || bytes == 0) return;
#ifdef ZDEPTH_HAVE_MPI
  // In chunks below INT_MAX bytes: MPI counts are int.
  constexpr std::size_t kChunk = std::size_t{1} << 30;
  for (std::size_t offset = 0; offset < bytes; offset += kChunk) {
    MPI_Request r;
    Check(MPI_Ibcast(static_cast<char*>(data) + offset, static_cast<int>(std::min(kChunk, bytes - offset)), MPI_BYTE,
                     root, MPI_COMM_WORLD, &r),
          what);
    WaitOne(&r, what);
  }
#else
  (void)data;
  (void)root;
  (void)what;
#endif
}

void Communicator::Broadcast(std::string* text, int root, const char* what) {
  if (!distributed()) return;
  std::uint64_t length = text->size();
  Broadcast(&length, sizeof length, root, what);
  text->resize(length);
  Broadcast(text->data(), length, root, what);
}

void Communicator::AllreduceSum(double* values, int count, const char* what) {
  if (!distributed() || count == 0) return;
#ifdef ZDEPTH_HAVE_MPI
  MPI_Request r;
  Check(MPI_Iallreduce(MPI_IN_PLACE, values, count, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD, &r), what);
  WaitOne(&r, what);
#else
  (void)values;
  (void)what;
#endif
}

bool Communicator::Any(bool flag, const char* what) {
  double v = flag ? 1.0 : 0.0;
  AllreduceSum(&v, 1, what);
  return v > 0.0;
}

Communicator::Request Communicator::StartAllreduceSum(float* values, std::size_t count) {
  Request request;
  if (!distributed() || count == 0) return request;
#ifdef ZDEPTH_HAVE_MPI
  if (count > static_cast<std::size_t>(INT32_MAX)) Abort("allreduce of more than 2^31 values");
  MPI_Request* r = new MPI_Request;
  Check(MPI_Iallreduce(MPI_IN_PLACE, values, static_cast<int>(count), MPI_FLOAT, MPI_SUM, MPI_COMM_WORLD, r),
        "gradient allreduce");
  request.handle = r;
#else
  (void)values;
#endif
  return request;
}

void Communicator::Progress(std::vector<Request>* requests) {
#ifdef ZDEPTH_HAVE_MPI
  for (Request& r : *requests) {
    if (r.handle == nullptr) continue;
    int done = 0;
    Check(MPI_Test(static_cast<MPI_Request*>(r.handle), &done, MPI_STATUS_IGNORE), "gradient allreduce");
  }
#else
  (void)requests;
#endif
}

void Communicator::Wait(std::vector<Request>* requests, const char* what) {
  for (Request& r : *requests) {
    if (r.handle == nullptr) continue;
#ifdef ZDEPTH_HAVE_MPI
    WaitOne(r.handle, what);
    delete static_cast<MPI_Request*>(r.handle);
#endif
    r.handle = nullptr;
  }
  requests->clear();
}

}  // namespace zdepth::dist
