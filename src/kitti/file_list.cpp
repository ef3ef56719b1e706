#include "src/kitti/file_list.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

#include "src/io/file_bytes.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/text_fields.h"

namespace zdepth::kitti {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool IsImagePath(const std::string& path) {
  const std::string ext = Lower(std::filesystem::path(path).extension().string());
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png";
}

bool HasWhitespace(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char c) { return IsBlank(c) || c == '\n'; });
}

void CheckCamera(int camera) {
  if (camera < 0 || camera > 3) {
    throw std::invalid_argument("KITTI raw path: camera " + std::to_string(camera) + " is not in 0..3");
  }
}

}  // namespace

std::vector<StereoListEntry> ParseStereoList(const std::string& text, const std::string& list_name) {
  std::vector<StereoListEntry> entries;
  const std::vector<std::string> lines = SplitLines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const int line_number = static_cast<int>(i) + 1;
    const std::vector<std::string> fields = SplitFields(line);
    if (fields.empty()) continue;
    const std::string where = "file list '" + list_name + "' line " + std::to_string(line_number) + ": ";
    if (line.find('\0') != std::string::npos) throw InputError(where + "contains a NUL byte");
    if (fields.size() != 2) {
      throw InputError(where + "expected '<left path> <right path>', found " +
                       std::to_string(fields.size()) + " field(s) in '" + Printable(line, 200) + "'");
    }
    for (const std::string& f : fields) {
      if (!IsImagePath(f)) throw InputError(where + "'" + Printable(f, 200) + "' is not a .jpg, .jpeg or .png path");
    }
    entries.push_back({fields[0], fields[1], line_number});
  }
  if (entries.empty()) throw InputError("file list '" + list_name + "': no entries");
  return entries;
}

std::vector<StereoListEntry> ReadStereoList(const std::string& list_path) {
  return ParseStereoList(ReadFileBytes(list_path, "file list", std::size_t{1} << 28), list_path);
}

void WriteStereoList(const std::string& list_path, const std::vector<StereoListEntry>& entries) {
  std::string text;
  for (const StereoListEntry& e : entries) {
    for (const std::string* p : {&e.left, &e.right}) {
      if (p->empty() || HasWhitespace(*p)) {
        throw std::invalid_argument("file list '" + list_path + "': path '" + *p +
                                    "' is empty or contains whitespace");
      }
    }
    text += e.left + " " + e.right + "\n";
  }
  WriteFileBytes(list_path, "file list", text);
}

std::string ResolveDataPath(const std::string& data_root, const std::string& relative) {
  return (std::filesystem::path(data_root) / relative).string();
}

KittiRawFrame ParseKittiRawPath(const std::string& relative_image_path) {
  std::vector<std::string> parts;
  std::size_t i = 0;
  const std::string& p = relative_image_path;
  while (i <= p.size()) {
    std::size_t j = p.find('/', i);
    if (j == std::string::npos) j = p.size();
    const std::string part = p.substr(i, j - i);
    if (!part.empty() && part != ".") parts.push_back(part);
    i = j + 1;
  }
  const auto fail = [&](const std::string& why) {
    return std::invalid_argument("KITTI raw image path '" + p + "': " + why +
                                 " (expected <date>/<drive>/image_0k/data/<frame>.<ext>)");
  };
  if (parts.size() != 5) throw fail(std::to_string(parts.size()) + " path components");
  const std::string& cam = parts[2];
  if (cam.size() != 8 || cam.compare(0, 7, "image_0") != 0 || cam[7] < '0' || cam[7] > '3') {
    throw fail("third component '" + cam + "' is not image_00..image_03");
  }
  if (parts[3] != "data") throw fail("fourth component '" + parts[3] + "' is not 'data'");
  const std::filesystem::path file(parts[4]);
  KittiRawFrame f;
  f.date = parts[0];
  f.drive = parts[1];
  f.camera = cam[7] - '0';
  f.frame = file.stem().string();
  f.extension = file.extension().string();
  if (f.frame.empty()) throw fail("empty frame id");
  return f;
}

std::string CalibrationDir(const KittiRawFrame& f) { return f.date; }

std::string VelodynePath(const KittiRawFrame& f) {
  return f.date + "/" + f.drive + "/velodyne_points/data/" + f.frame + ".bin";
}

std::string ImagePath(const KittiRawFrame& f, int camera) {
  CheckCamera(camera);
  return f.date + "/" + f.drive + "/image_0" + std::to_string(camera) + "/data/" + f.frame + f.extension;
}

std::string GroundTruthDepthPath(const KittiRawFrame& f, int camera) {
  CheckCamera(camera);
  return f.date + "/" + f.drive + "/proj_depth/groundtruth/image_0" + std::to_string(camera) + "/" +
         f.frame + ".png";
}

}  // namespace zdepth::kitti
