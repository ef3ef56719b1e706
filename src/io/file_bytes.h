#ifndef ZDEPTH_SRC_IO_FILE_BYTES_H_
#define ZDEPTH_SRC_IO_FILE_BYTES_H_

// Whole-file reads and writes shared by the binary and text readers, with the errors every reader
// gives: InputError (src/io/stereo_pair.h) "<what> '<path>': <reason>".

#include <string>

namespace zdepth {

// Reads every byte of a regular file. Throws InputError naming the file if it is missing,
// not a regular file, unreadable, or larger than max_bytes (a guard for the fuzz tests
// and for a list or calibration path that points at a huge file by mistake).
std::string ReadFileBytes(const std::string& path, const std::string& what,
                          std::size_t max_bytes = std::size_t{1} << 32);

// Writes bytes to path (creating or truncating it). Throws std::runtime_error naming the
// file if it cannot be opened or written completely.
void WriteFileBytes(const std::string& path, const std::string& what, const std::string& bytes);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IO_FILE_BYTES_H_
