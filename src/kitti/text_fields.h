#ifndef ZDEPTH_SRC_KITTI_TEXT_FIELDS_H_
#define ZDEPTH_SRC_KITTI_TEXT_FIELDS_H_

// Line and field splitting shared by the text readers (file lists, calibration files) and
// quoting of untrusted text in error messages.

#include <cstddef>
#include <string>
#include <vector>

namespace zdepth::kitti {

// Space, tab, '\r', '\v', '\f' (a CRLF line keeps its '\r' until trimmed or split).
bool IsBlank(char c);
std::string Trim(const std::string& s);
// The lines of text split at '\n'; a final line without '\n' counts, an empty tail does not.
std::vector<std::string> SplitLines(const std::string& text);
// The non-blank runs of a line.
std::vector<std::string> SplitFields(const std::string& line);
// At most max_chars of s with non-printable bytes as '?' and "..." if cut.
std::string Printable(const std::string& s, std::size_t max_chars = 80);

}  // namespace zdepth::kitti

#endif  // ZDEPTH_SRC_KITTI_TEXT_FIELDS_H_
