#include "src/kitti/npy.h"

#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>

#include "src/io/stereo_pair.h"
#include "src/io/file_bytes.h"
#include "src/kitti/little_endian.h"
#include "src/kitti/text_fields.h"

namespace zdepth::kitti {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicSize = 6;

// The header dict's three values.
struct NpyHeader {
  std::optional<std::string> descr;
  std::optional<bool> fortran_order;
  std::optional<std::vector<std::int64_t>> shape;
};

// A recursive-descent parser for the subset of Python literals numpy writes in a header:
// a dict of string keys to a string, True/False, or a tuple of non-negative integers.
class HeaderParser {
 public:
  HeaderParser(const std::string& text, const std::string& name) : s_(text), name_(name) {}

  NpyHeader Parse() {
    NpyHeader h;
    Expect('{');
    while (true) {
      SkipSpace();
      if (Peek() == '}') break;
      const std::string key = ParseString();
      Expect(':');
      if (key == "descr") {
        if (h.descr) Fail("key 'descr' given twice");
        h.descr = ParseString();
      } else if (key == "fortran_order") {
        if (h.fortran_order) Fail("key 'fortran_order' given twice");
        h.fortran_order = ParseBool();
      } else if (key == "shape") {
        if (h.shape) Fail("key 'shape' given twice");
        h.shape = ParseTuple();
      } else {
        Fail("unexpected key '" + Printable(key) + "'");
      }
      SkipSpace();
      if (Peek() == ',') {
        ++i_;
        continue;
      }
      if (Peek() != '}') Fail("expected ',' or '}'");
    }
    Expect('}');
    SkipSpace();
    if (i_ != s_.size()) Fail("text after the header dict");
    if (!h.descr || !h.fortran_order || !h.shape) {
      Fail("the header dict needs the keys 'descr', 'fortran_order' and 'shape'");
    }
    return h;
  }

 private:
  [[noreturn]] void Fail(const std::string& why) const {
    throw InputError("npy '" + name_ + "': header " + why + " (header: " + Printable(s_) + ")");
  }
  char Peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  void SkipSpace() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }
  void Expect(char c) {
    SkipSpace();
    if (Peek() != c) Fail(std::string("expected '") + c + "'");
    ++i_;
  }
  std::string ParseString() {
    SkipSpace();
    const char quote = Peek();
    if (quote != '\'' && quote != '"') Fail("expected a quoted string");
    ++i_;
    const std::size_t end = s_.find(quote, i_);
    if (end == std::string::npos) Fail("unterminated string");
    std::string out = s_.substr(i_, end - i_);
    if (out.find('\\') != std::string::npos) Fail("escape sequences are not supported");
    i_ = end + 1;
    return out;
  }
  bool ParseBool() {
    SkipSpace();
    if (s_.compare(i_, 4, "True") == 0) {
      i_ += 4;
      return true;
    }
    if (s_.compare(i_, 5, "False") == 0) {
      i_ += 5;
      return false;
    }
    Fail("expected True or False");
  }
  std::vector<std::int64_t> ParseTuple() {
    Expect('(');
    std::vector<std::int64_t> dims;
    while (true) {
      SkipSpace();
      if (Peek() == ')') break;
      if (Peek() < '0' || Peek() > '9') Fail("expected a non-negative integer in the shape");
      std::int64_t v = 0;
      while (Peek() >= '0' && Peek() <= '9') {
        if (v > (std::numeric_limits<std::int64_t>::max() - 9) / 10) Fail("shape dimension too large");
        v = v * 10 + (s_[i_++] - '0');
      }
      if (Peek() == 'L') ++i_;  // Python 2 long literal
      dims.push_back(v);
      SkipSpace();
      if (Peek() == ',') {
        ++i_;
        continue;
      }
      if (Peek() != ')') Fail("expected ',' or ')' in the shape");
    }
    ++i_;
    return dims;
  }

  const std::string& s_;
  const std::string& name_;
  std::size_t i_ = 0;
};

}  // namespace

Image NpyFloatStack::Slice(int n) const {
  if (n < 0 || n >= count) throw std::out_of_range("NpyFloatStack::Slice: index out of range");
  Image image(width, height, 1);
  const std::size_t plane = image.plane_size();
  std::copy(data.begin() + static_cast<std::ptrdiff_t>(plane * n),
            data.begin() + static_cast<std::ptrdiff_t>(plane * (n + 1)), image.data.begin());
  return image;
}

NpyFloatStack ParseNpyFloatStack(const std::string& bytes, const std::string& name, const NpyReadOptions& options) {
  const std::string where = "npy '" + name + "': ";
  if (bytes.size() < kMagicSize + 2 || bytes.compare(0, kMagicSize, kMagic, kMagicSize) != 0) {
    throw InputError(where + "not a .npy file (bad magic)");
  }
  const int major = static_cast<unsigned char>(bytes[6]);
  const int minor = static_cast<unsigned char>(bytes[7]);
  std::size_t preamble = 0;
  std::size_t header_len = 0;
  if (major == 1 && minor == 0) {
    preamble = 10;
    if (bytes.size() < preamble) throw InputError(where + "truncated before the header length");
    header_len = LoadLe16(bytes.data() + 8);
  } else if ((major == 2 || major == 3) && minor == 0) {
    preamble = 12;
    if (bytes.size() < preamble) throw InputError(where + "truncated before the header length");
    header_len = LoadLe32(bytes.data() + 8);
  } else {
    throw InputError(where + "unsupported format version " + std::to_string(major) + "." + std::to_string(minor));
  }
  if (header_len > bytes.size() - preamble) {
    throw InputError(where + "header of " + std::to_string(header_len) + " bytes is longer than the file");
  }
  const std::string header_text = bytes.substr(preamble, header_len);
  const NpyHeader h = HeaderParser(header_text, name).Parse();

  if (*h.descr != "<f4") {
    if (*h.descr == ">f4") throw InputError(where + "dtype '>f4' is big-endian float32; need little-endian '<f4'");
    throw InputError(where + "dtype '" + Printable(*h.descr) + "' is not little-endian float32 ('<f4')");
  }
  if (*h.fortran_order) throw InputError(where + "fortran_order is True; need C order");
  std::vector<std::int64_t> shape = *h.shape;
  if (shape.size() == 2 && options.accept_rank2) shape.insert(shape.begin(), 1);
  if (shape.size() != 3) {
    throw InputError(where + "rank " + std::to_string(h.shape->size()) + " array; need (N, H, W)" +
                     (options.accept_rank2 ? " or (H, W)" : ""));
  }
  const std::size_t data_bytes = bytes.size() - preamble - header_len;
  // Product checked against the file size before any allocation (with overflow guards).
  // Saturating product: any count above `cap` is already more than the file holds.
  const std::uint64_t cap = data_bytes / 4 + 1;
  std::uint64_t elements = 1;
  for (std::int64_t d : shape) {
    if (d > std::numeric_limits<int>::max()) throw InputError(where + "shape dimension " + std::to_string(d) + " too large");
    const auto ud = static_cast<std::uint64_t>(d);
    elements = (ud != 0 && elements > cap / ud) ? cap : elements * ud;
  }
  if (elements * 4 != data_bytes) {
    throw InputError(where + "shape (" + std::to_string(shape[0]) + ", " + std::to_string(shape[1]) + ", " +
                     std::to_string(shape[2]) + ") needs " +
                     (elements * 4 > data_bytes ? "more than " : "") + std::to_string(elements * 4) +
                     " data bytes, the file has " + std::to_string(data_bytes) +
                     (elements * 4 > data_bytes ? " (truncated)" : ""));
  }
  NpyFloatStack stack;
  stack.count = static_cast<int>(shape[0]);
  stack.height = static_cast<int>(shape[1]);
  stack.width = static_cast<int>(shape[2]);
  stack.data.resize(static_cast<std::size_t>(elements));
  const char* p = bytes.data() + preamble + header_len;
  for (float& v : stack.data) {
    v = LoadLeFloat(p);
    p += 4;
  }
  return stack;
}

NpyFloatStack ReadNpyFloatStack(const std::string& path, const NpyReadOptions& options) {
  return ParseNpyFloatStack(ReadFileBytes(path, "npy"), path, options);
}

std::string NpyFloatStackBytes(const NpyFloatStack& s) {
  if (s.count < 0 || s.height < 0 || s.width < 0 ||
      s.data.size() != static_cast<std::size_t>(s.count) * s.height * s.width) {
    throw std::invalid_argument("NpyFloatStackBytes: data size does not match the shape");
  }
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(s.count) + ", " +
                       std::to_string(s.height) + ", " + std::to_string(s.width) + "), }";
  // numpy pads with spaces and ends with '\n' so that the data starts at a multiple of 64.
  const std::size_t preamble = 10;
  const std::size_t total = (preamble + header.size() + 1 + 63) / 64 * 64;
  header.append(total - preamble - header.size() - 1, ' ');
  header.push_back('\n');
  std::string bytes(kMagic, kMagicSize);
  bytes.push_back('\x01');
  bytes.push_back('\x00');
  AppendLe16(static_cast<std::uint16_t>(header.size()), &bytes);
  bytes += header;
  bytes.reserve(bytes.size() + 4 * s.data.size());
  for (float v : s.data) AppendLeFloat(v, &bytes);
  return bytes;
}

void WriteNpyFloatStack(const std::string& path, const NpyFloatStack& stack) {
  WriteFileBytes(path, "npy", NpyFloatStackBytes(stack));
}

NpyFloatStack StackImages(const std::vector<Image>& images) {
  NpyFloatStack s;
  s.count = static_cast<int>(images.size());
  if (!images.empty()) {
    s.height = images[0].height;
    s.width = images[0].width;
  }
  for (const Image& im : images) {
    if (im.channels != 1 || im.width != s.width || im.height != s.height) {
      throw std::invalid_argument("StackImages: images must be 1-channel and of one size");
    }
    s.data.insert(s.data.end(), im.data.begin(), im.data.end());
  }
  return s;
}

}  // namespace zdepth::kitti
