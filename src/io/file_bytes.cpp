#include "src/io/file_bytes.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "src/io/stereo_pair.h"

namespace zdepth {

std::string ReadFileBytes(const std::string& path, const std::string& what, std::size_t max_bytes) {
  const std::string name = what + " '" + path + "': ";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(name + "no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(name + "not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(name + "cannot read its size (" + ec.message() + ")");
  if (size > max_bytes) {
    throw InputError(name + "file of " + std::to_string(size) + " bytes exceeds the limit of " +
                     std::to_string(max_bytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(name + "cannot open the file");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<std::size_t>(in.gcount()) != bytes.size()) {
    throw InputError(name + "read " + std::to_string(in.gcount()) + " of " +
                     std::to_string(bytes.size()) + " bytes");
  }
  return bytes;
}

void WriteFileBytes(const std::string& path, const std::string& what, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(what + " '" + path + "': cannot open the file for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.flush();
  if (!out) throw std::runtime_error(what + " '" + path + "': write failed");
}

}  // namespace zdepth
