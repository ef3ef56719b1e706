#include "src/nn/conv_precision.h"

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

#include <atomic>

namespace zdepth::nn {
namespace {

std::atomic<ConvPrecision> g_precision{ConvPrecision::kFp32};

}  // namespace

ConvPrecision ActiveConvPrecision() { return g_precision.load(std::memory_order_relaxed); }

void SetConvPrecision(ConvPrecision precision) { g_precision.store(precision, std::memory_order_relaxed); }

const char* ConvPrecisionName(ConvPrecision precision) {
  return precision == ConvPrecision::kBf16 ? "bf16" : "fp32";
}

bool ParseConvPrecision(const std::string& name, ConvPrecision* precision) {
  if (name == "fp32") *precision = ConvPrecision::kFp32;
  else if (name == "bf16") *precision = ConvPrecision::kBf16;
  else return false;
  return true;
}

bool Bf16Native() {
#if defined(__AVX512BF16__) && (defined(__x86_64__) || defined(__i386__))
  // CPUID leaf 7, sub-leaf 1: EAX bit 5 is AVX512_BF16.
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if (!__get_cpuid_count(7, 1, &eax, &ebx, &ecx, &edx)) return false;
  return (eax & (1u << 5)) != 0;
#else
  return false;
#endif
}

}  // namespace zdepth::nn
