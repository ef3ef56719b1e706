#ifndef ZDEPTH_SRC_KITTI_FILE_LIST_H_
#define ZDEPTH_SRC_KITTI_FILE_LIST_H_

// monodepth-style stereo file lists (train/val/test_files.txt, eigen_test_files.txt):
// one pair per line, "<left path> <right path>", both relative to a data root, e.g.
//   2011_09_26/2011_09_26_drive_0002_sync/image_02/data/0000000069.jpg 2011_09_26/2011_09_26_drive_0002_sync/image_03/data/0000000069.jpg
// Paths are JPEG or PNG (.jpg, .jpeg, .png, any case). Blank lines (also whitespace-only)
// are skipped, a trailing '\r' (CRLF files) is dropped, fields are separated by spaces
// or tabs. Paths containing whitespace cannot be expressed (monodepth splits on it too).
//
// KITTI raw paths have the form <date>/<drive>/image_0<k>/data/<frame>.<ext>; the helpers
// below derive the other files of a frame from the left path, as the evaluation script
// does (it takes the date, drive and frame id from the components of the left path).

#include <string>
#include <vector>

namespace zdepth::kitti {

struct StereoListEntry {
  std::string left;   // relative to the data root
  std::string right;
  int line = 0;       // 1-based line number in the list file (0 for entries built in code)
};

// Throws InputError (src/io/stereo_pair.h) naming the list file, and the line number for a
// line with other than two fields or a path that is not .jpg/.jpeg/.png. A file without
// any entry is an error too.
std::vector<StereoListEntry> ReadStereoList(const std::string& list_path);

// The same, parsing text already in memory; list_name is used in the messages.
std::vector<StereoListEntry> ParseStereoList(const std::string& text, const std::string& list_name);

// Writes "<left> <right>\n" per entry (LF line ends). Throws std::invalid_argument for a
// path that is empty or contains whitespace, std::runtime_error if the file cannot be written.
void WriteStereoList(const std::string& list_path, const std::vector<StereoListEntry>& entries);

// data_root / relative (std::filesystem semantics: an absolute relative path is kept).
std::string ResolveDataPath(const std::string& data_root, const std::string& relative);

// The components of a KITTI raw image path <date>/<drive>/image_0<k>/data/<frame>.<ext>.
struct KittiRawFrame {
  std::string date;    // "2011_09_26"
  std::string drive;   // "2011_09_26_drive_0002_sync"
  int camera = 2;      // k of image_0k: 2 = left colour, 3 = right colour (0, 1 grey)
  std::string frame;   // "0000000069": the file name without extension (the script takes its
                       // first 10 characters, the same for KITTI's 10-digit names)
  std::string extension;  // ".jpg"
};

// Parses a relative image path (leading "./" and repeated '/' tolerated). Throws
// std::invalid_argument naming the path if it does not have the five components above,
// with image_00..image_03 and "data".
KittiRawFrame ParseKittiRawPath(const std::string& relative_image_path);

// Relative paths derived from a frame (camera in 0..3, else std::invalid_argument):
std::string CalibrationDir(const KittiRawFrame& f);        // <date>
std::string VelodynePath(const KittiRawFrame& f);          // <date>/<drive>/velodyne_points/data/<frame>.bin
std::string ImagePath(const KittiRawFrame& f, int camera); // <date>/<drive>/image_0<camera>/data/<frame><ext>
// <date>/<drive>/proj_depth/groundtruth/image_0<camera>/<frame>.png (the synthetic world's
// dense GT; the KITTI depth benchmark keeps the same sub-path under its own drive folders).
std::string GroundTruthDepthPath(const KittiRawFrame& f, int camera);

}  // namespace zdepth::kitti

#endif  // ZDEPTH_SRC_KITTI_FILE_LIST_H_
