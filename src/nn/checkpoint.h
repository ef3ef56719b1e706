#ifndef ZDEPTH_SRC_NN_CHECKPOINT_H_
#define ZDEPTH_SRC_NN_CHECKPOINT_H_

// One binary file holding the parameters (and optionally the Adam state) of one or more
// networks. Little-endian layout:
//   "ZDCHKPT\0"  u32 format version (2)  str metadata  u32 section count
//   per section: str name, str architecture (DepthNetConfig::Describe()), u32 tensor count,
//                per tensor: str name, u32 rank, u32 dims[rank];  u32 has_adam, i64 adam step
//   then per section, per tensor: float32 values; if has_adam: float32 m[total], v[total]
//   u64 FNV-1a hash of every preceding byte
// (str = u32 length + bytes). The metadata is free text owned by the caller (a training run
// stores its step, data-loader state and options there, src/training/training_state.h); it is
// covered by the hash like everything else. Saving writes <path>.tmp.<pid>, flushes it to disk and renames
// it over path, so a crash never leaves a half-written checkpoint under the real name.
// Loading reads and validates the whole file (magic, version, hash, sections, names,
// architectures, shapes, no trailing bytes) before touching any network; every mismatch is a
// CheckpointError naming the file and what differs.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/nn/adam.h"
#include "src/nn/parameter_set.h"

namespace zdepth::nn {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr std::uint32_t kCheckpointVersion = 2;

struct CheckpointSection {
  std::string name;           // e.g. "depthnet"
  std::string architecture;   // the network's Describe()
  ParameterSet<float>* params = nullptr;
  Adam<float>* adam = nullptr;  // saved / restored when not null
};

void SaveCheckpoint(const std::string& path, const std::vector<CheckpointSection>& sections,
                    const std::string& metadata = "");

// Restores every section; a section with adam == nullptr ignores optimizer state in the file,
// one with an optimizer requires it. metadata (if not null) receives the stored metadata.
void LoadCheckpoint(const std::string& path, const std::vector<CheckpointSection>& sections,
                    std::string* metadata = nullptr);

// The metadata of a checkpoint, after validating the file's magic, version and hash (e.g. to
// learn which networks to build before loading them).
std::string ReadCheckpointMetadata(const std::string& path);

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_CHECKPOINT_H_
