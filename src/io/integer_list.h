#ifndef ZDEPTH_SRC_IO_INTEGER_LIST_H_
#define ZDEPTH_SRC_IO_INTEGER_LIST_H_

// Comma-separated integers of a command-line flag, e.g. --patch_sizes 5,5,7,9.

#include <string>
#include <vector>

namespace zdepth {

// Throws InputError (src/io/stereo_pair.h) "<flag>: '<item>' is not an integer" or
// "<flag>: empty".
std::vector<int> ParseIntegerList(const std::string& text, const std::string& flag);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IO_INTEGER_LIST_H_
