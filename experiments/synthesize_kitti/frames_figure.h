#ifndef ZDEPTH_EXPERIMENTS_SYNTHESIZE_KITTI_FRAMES_FIGURE_H_
#define ZDEPTH_EXPERIMENTS_SYNTHESIZE_KITTI_FRAMES_FIGURE_H_

// A picture of a generated world, read back through the KITTI readers (src/kitti), one row
// per test frame: image_02 with the velodyne points projected by P_rect_02 R_rect_00 [R|T]
// (coloured by camera-Z depth), the dense depth colour map (disparity f B / Z, turbo), and
// the regions where a photometric loss has nothing to match: textureless (7 x 7 grey
// standard deviation < 0.006, blue) and dark (7 x 7 mean < 0.08, magenta).

#include <string>

namespace zdepth {

// Throws (InputError / std::runtime_error naming the file) if the world is incomplete.
void DrawFramesFigure(const std::string& world_dir, const std::string& png_path, int frames);

}  // namespace zdepth

#endif  // ZDEPTH_EXPERIMENTS_SYNTHESIZE_KITTI_FRAMES_FIGURE_H_
