#ifndef ZDEPTH_SRC_DISTRIBUTED_GRADIENT_BUCKETS_H_
#define ZDEPTH_SRC_DISTRIBUTED_GRADIENT_BUCKETS_H_

// The gradient average of data-parallel training, overlapped with the backward pass as
// PyTorch's DistributedDataParallel does it:
//   the parameter tensors of a ParameterSet, taken in reverse registration order (the order
//   in which the backward finishes them: decoder before encoder), are grouped into buckets of
//   about bucket_bytes; since consecutive tensors are adjacent in the flat gradient buffer, a
//   bucket is one contiguous range.
//   ParameterSet's gradient-ready hook (called by each layer's backward once its tensors'
//   gradients are final) counts the bucket's tensors down; the last one starts an
//   MPI_Iallreduce (sum) of the bucket while the backward goes on through earlier layers.
//   Finish() starts what has not started (tensors no layer reported), waits for all
//   buckets, and divides by the number of ranks: every rank then holds the mean gradient over
//   the global batch (each rank's own gradient is the mean over its local batch).

#include <cstddef>
#include <vector>

#include "src/distributed/communicator.h"
#include "src/nn/parameter_set.h"

namespace zdepth::dist {

class GradientBuckets {
 public:
  // Installs the hook on params (which must outlive this object, or its hook be cleared
  // first: the destructor clears it). bucket_bytes > 0.
  GradientBuckets(Communicator* comm, nn::ParameterSet<float>* params, std::size_t bucket_bytes);
  ~GradientBuckets();
  GradientBuckets(const GradientBuckets&) = delete;
  GradientBuckets& operator=(const GradientBuckets&) = delete;

  // Before the backward: every bucket back to waiting for its tensors.
  void Begin();
  // After the backward: all sums complete, divided by the rank count. Returns the seconds
  // spent waiting here (the communication the backward did not hide).
  double Finish();

  struct Bucket {
    std::size_t offset = 0, count = 0;  // range of the flat gradient buffer
    int tensors = 0;                    // parameter tensors in it
    int pending = 0;                    // of those, not yet reported in this backward
    bool started = false;
  };
  const std::vector<Bucket>& buckets() const { return buckets_; }
  // Buckets whose allreduce started inside the backward (before Finish) in the last step.
  int started_during_backward() const { return started_during_backward_; }

 private:
  void Ready(int tensor);
  void Start(int bucket);

  Communicator* comm_;
  nn::ParameterSet<float>* params_;
  std::vector<Bucket> buckets_;
  std::vector<int> bucket_of_;  // [tensor index] -> bucket
  std::vector<char> reported_;  // [tensor index]: reported in this backward
  std::vector<Communicator::Request> requests_;
  int started_during_backward_ = 0;
};

}  // namespace zdepth::dist

#endif  // ZDEPTH_SRC_DISTRIBUTED_GRADIENT_BUCKETS_H_
