#include "src/nn/checkpoint.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

namespace zdepth::nn {

namespace {

constexpr char kMagic[8] = {'Z', 'D', 'C', 'H', 'K', 'P', 'T', '\0'};

std::uint64_t Fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

class Writer {
 public:
  template <typename V>
  void Put(V v) {
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof(V));
  }
  void PutString(const std::string& s) {
    Put(static_cast<std::uint32_t>(s.size()));
    bytes_.append(s);
  }
  void PutFloats(const float* p, std::size_t n) { bytes_.append(reinterpret_cast<const char*>(p), n * sizeof(float)); }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  Reader(const std::string& bytes, std::size_t end, const std::string& path) : bytes_(bytes), end_(end), path_(path) {}
  template <typename V>
  V Get(const char* what) {
    V v;
    Need(sizeof(V), what);
    std::memcpy(&v, bytes_.data() + pos_, sizeof(V));
    pos_ += sizeof(V);
    return v;
  }
  std::string GetString(const char* what) {
    const auto n = Get<std::uint32_t>(what);
    Need(n, what);
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  // Start of n floats (possibly unaligned: only ever memcpy'd).
  const char* Floats(std::size_t n, const char* what) { return Bytes(n * sizeof(float), what); }
  const char* Bytes(std::size_t n, const char* what) {
    Need(n, what);
    const char* p = bytes_.data() + pos_;
    pos_ += n;
    return p;
  }
  std::size_t pos() const { return pos_; }

 private:
  void Need(std::size_t n, const char* what) const {
    if (n > end_ - pos_)
      throw CheckpointError("checkpoint '" + path_ + "' is truncated: it ends inside " + what);
  }
  const std::string& bytes_;
  std::size_t end_;
  std::size_t pos_ = 0;
  const std::string& path_;
};

std::string ShapeString(const std::vector<int>& shape) {
  std::ostringstream s;
  s << "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s << (i ? ", " : "") << shape[i];
  s << ")";
  return s.str();
}

}  // namespace

void SaveCheckpoint(const std::string& path, const std::vector<CheckpointSection>& sections,
                    const std::string& metadata) {
  Writer w;
  w.bytes().append(kMagic, sizeof(kMagic));
  w.Put(kCheckpointVersion);
  w.PutString(metadata);
  w.Put(static_cast<std::uint32_t>(sections.size()));
  for (const auto& sec : sections) {
    w.PutString(sec.name);
    w.PutString(sec.architecture);
    const auto& entries = sec.params->entries();
    w.Put(static_cast<std::uint32_t>(entries.size()));
    for (const auto& e : entries) {
      w.PutString(e.name);
      w.Put(static_cast<std::uint32_t>(e.shape.size()));
      for (int d : e.shape) w.Put(static_cast<std::uint32_t>(d));
    }
    w.Put(static_cast<std::uint32_t>(sec.adam != nullptr));
    w.Put(static_cast<std::int64_t>(sec.adam != nullptr ? sec.adam->step() : 0));
  }
  for (const auto& sec : sections) {
    w.PutFloats(sec.params->values(), sec.params->size());
    if (sec.adam != nullptr) {
      w.PutFloats(sec.adam->first_moment(), sec.adam->size());
      w.PutFloats(sec.adam->second_moment(), sec.adam->size());
    }
  }
  w.Put(Fnv1a(w.bytes()));

  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw CheckpointError("cannot write checkpoint '" + tmp + "': " + std::strerror(errno));
  const bool ok = std::fwrite(w.bytes().data(), 1, w.bytes().size(), f) == w.bytes().size() && std::fflush(f) == 0 &&
                  fsync(fileno(f)) == 0;
  const int err = errno;
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw CheckpointError("writing checkpoint '" + tmp + "' failed: " + std::strerror(err));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int rerr = errno;
    std::remove(tmp.c_str());
    throw CheckpointError("cannot rename '" + tmp + "' to '" + path + "': " + std::strerror(rerr));
  }
}

namespace {

// Reads path, checks magic, version and hash; returns the bytes, with the body's end in *body.
std::string ReadValidated(const std::string& path, std::size_t* body) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError("cannot open checkpoint '" + path + "'");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    throw CheckpointError("'" + path + "' is not a zdepth checkpoint (bad magic number)");
  if (bytes.size() < sizeof(kMagic) + sizeof(std::uint64_t))
    throw CheckpointError("checkpoint '" + path + "' is truncated");
  *body = bytes.size() - sizeof(std::uint64_t);
  Reader r(bytes, *body, path);
  r.Bytes(sizeof(kMagic), "the magic number");
  const auto version = r.Get<std::uint32_t>("the format version");
  if (version != kCheckpointVersion)
    throw CheckpointError("checkpoint '" + path + "' has format version " + std::to_string(version) +
                          ", this build reads version " + std::to_string(kCheckpointVersion));
  std::uint64_t stored_hash;
  std::memcpy(&stored_hash, bytes.data() + *body, sizeof(stored_hash));
  if (stored_hash != Fnv1a(bytes.substr(0, *body)))
    throw CheckpointError("checkpoint '" + path + "' is corrupt or truncated (content hash mismatch)");
  return bytes;
}

}  // namespace

std::string ReadCheckpointMetadata(const std::string& path) {
  std::size_t body = 0;
  const std::string bytes = ReadValidated(path, &body);
  Reader r(bytes, body, path);
  r.Bytes(sizeof(kMagic) + sizeof(std::uint32_t), "the header");
  return r.GetString("the metadata");
}

void LoadCheckpoint(const std::string& path, const std::vector<CheckpointSection>& sections, std::string* metadata) {
  std::size_t body = 0;
  const std::string bytes = ReadValidated(path, &body);
  Reader r(bytes, body, path);
  r.Bytes(sizeof(kMagic) + sizeof(std::uint32_t), "the header");
  const std::string stored_metadata = r.GetString("the metadata");
  const auto count = r.Get<std::uint32_t>("the section count");
  if (count != sections.size())
    throw CheckpointError("checkpoint '" + path + "' holds " + std::to_string(count) + " networks, expected " +
                          std::to_string(sections.size()));
  std::vector<bool> has_adam(count);
  std::vector<std::int64_t> adam_step(count);
  for (std::uint32_t k = 0; k < count; ++k) {
    const CheckpointSection& sec = sections[k];
    const std::string name = r.GetString("a section name");
    if (name != sec.name)
      throw CheckpointError("checkpoint '" + path + "': section " + std::to_string(k) + " is '" + name +
                            "', expected '" + sec.name + "'");
    const std::string arch = r.GetString("an architecture");
    if (arch != sec.architecture)
      throw CheckpointError("checkpoint '" + path + "': " + name + " architecture mismatch: file has '" + arch +
                            "', the network is '" + sec.architecture + "'");
    const auto& entries = sec.params->entries();
    const auto tensors = r.Get<std::uint32_t>("a tensor count");
    if (tensors != entries.size())
      throw CheckpointError("checkpoint '" + path + "': " + name + " has " + std::to_string(tensors) +
                            " tensors, the network " + std::to_string(entries.size()));
    for (const auto& e : entries) {
      const std::string tname = r.GetString("a tensor name");
      const auto rank = r.Get<std::uint32_t>("a tensor rank");
      if (rank > 8) throw CheckpointError("checkpoint '" + path + "': tensor '" + tname + "' has rank " + std::to_string(rank));
      std::vector<int> shape(rank);
      for (auto& d : shape) d = static_cast<int>(r.Get<std::uint32_t>("a tensor size"));
      if (tname != e.name || shape != e.shape)
        throw CheckpointError("checkpoint '" + path + "': tensor '" + tname + "' " + ShapeString(shape) +
                              " does not match the network's '" + e.name + "' " + ShapeString(e.shape));
    }
    has_adam[k] = r.Get<std::uint32_t>("the optimizer flag") != 0;
    adam_step[k] = r.Get<std::int64_t>("the optimizer step");
    if (sec.adam != nullptr && !has_adam[k])
      throw CheckpointError("checkpoint '" + path + "': " + name + " has no optimizer state to resume from");
    if (sec.adam != nullptr && sec.adam->size() != sec.params->size())
      throw CheckpointError("optimizer for " + name + " has " + std::to_string(sec.adam->size()) +
                            " moments, the network " + std::to_string(sec.params->size()) + " parameters");
  }
  std::vector<const char*> values(count), m(count), v(count);
  for (std::uint32_t k = 0; k < count; ++k) {
    const std::size_t n = sections[k].params->size();
    values[k] = r.Floats(n, "the parameter values");
    if (has_adam[k]) {
      m[k] = r.Floats(n, "the optimizer moments");
      v[k] = r.Floats(n, "the optimizer moments");
    }
  }
  if (r.pos() != body)
    throw CheckpointError("checkpoint '" + path + "' has " + std::to_string(body - r.pos()) +
                          " unexpected bytes after the data");
  for (std::uint32_t k = 0; k < count; ++k) {
    const CheckpointSection& sec = sections[k];
    const std::size_t n = sec.params->size();
    std::memcpy(sec.params->values(), values[k], n * sizeof(float));
    if (sec.adam != nullptr) {
      std::memcpy(sec.adam->first_moment(), m[k], n * sizeof(float));
      std::memcpy(sec.adam->second_moment(), v[k], n * sizeof(float));
      sec.adam->set_step(adam_step[k]);
    }
  }
  if (metadata != nullptr) *metadata = stored_metadata;
}

}  // namespace zdepth::nn
