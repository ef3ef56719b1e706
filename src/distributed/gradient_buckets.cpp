#include "src/distributed/gradient_buckets.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace zdepth::dist {

GradientBuckets::GradientBuckets(Communicator* comm, nn::ParameterSet<float>* params, std::size_t bucket_bytes)
    : comm_(comm), params_(params) {
  if (bucket_bytes == 0) throw std::invalid_argument("GradientBuckets: bucket_bytes must be > 0");
  const auto& entries = params->entries();
  bucket_of_.assign(entries.size(), -1);
  reported_.assign(entries.size(), 0);
  for (int t = static_cast<int>(entries.size()) - 1; t >= 0; --t) {
    const std::size_t bytes = entries[t].count * sizeof(float);
    if (buckets_.empty() || buckets_.back().count * sizeof(float) + bytes > bucket_bytes) {
      if (!buckets_.empty() && buckets_.back().tensors == 0) throw std::logic_error("GradientBuckets: empty bucket");
      buckets_.push_back({entries[t].offset + entries[t].count, 0, 0, 0, false});
    }
    Bucket& b = buckets_.back();
    if (entries[t].offset + entries[t].count != b.offset)
      throw std::logic_error("GradientBuckets: parameter tensors are not adjacent in registration order");
    b.offset = entries[t].offset;
    b.count += entries[t].count;
    ++b.tensors;
    bucket_of_[t] = static_cast<int>(buckets_.size()) - 1;
  }
  params_->set_gradient_ready_hook([this](int tensor) { Ready(tensor); });
}

GradientBuckets::~GradientBuckets() { params_->set_gradient_ready_hook(nullptr); }

void GradientBuckets::Begin() {
  for (Bucket& b : buckets_) {
    b.pending = b.tensors;
    b.started = false;
  }
  started_during_backward_ = 0;
  std::fill(reported_.begin(), reported_.end(), 0);
}

void GradientBuckets::Start(int bucket) {
  Bucket& b = buckets_[bucket];
  b.started = true;
  requests_.push_back(comm_->StartAllreduceSum(params_->gradients() + b.offset, b.count));
}

void GradientBuckets::Ready(int tensor) {
  if (reported_[tensor]) return;  // reported twice: the first report counted
  reported_[tensor] = 1;
  Bucket& b = buckets_[bucket_of_[tensor]];
  if (b.started) return;
  if (--b.pending == 0) {
    Start(bucket_of_[tensor]);
    ++started_during_backward_;
  }
  comm_->Progress(&requests_);
}

double GradientBuckets::Finish() {
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < static_cast<int>(buckets_.size()); ++k)
    if (!buckets_[k].started) Start(k);
  comm_->Wait(&requests_, "gradient allreduce");
  if (comm_->size() > 1) {
    const float inverse = 1.0f / static_cast<float>(comm_->size());
    float* g = params_->gradients();
    const std::int64_t n = static_cast<std::int64_t>(params_->size());
#pragma omp parallel for schedule(static) if (n > 65536)
    for (std::int64_t i = 0; i < n; ++i) g[i] *= inverse;
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace zdepth::dist
