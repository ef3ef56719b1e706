#include "src/world/kitti_rig.h"

#include <array>
#include <string>

namespace zdepth {
namespace world {

namespace {

// One camera's block, as the numbers appear in the file (row by row).
struct Block {
  std::array<double, 2> S;
  std::array<double, 9> K;
  std::array<double, 5> D;
  std::array<double, 9> R;
  std::array<double, 3> T;
  std::array<double, 2> S_rect;
  std::array<double, 9> R_rect;
  std::array<double, 12> P_rect;
};

template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> FromRows(const double* v) {
  Eigen::Matrix<double, Rows, Cols> m;
  for (int i = 0; i < Rows; ++i)
    for (int j = 0; j < Cols; ++j) m(i, j) = v[i * Cols + j];
  return m;
}

}  // namespace

kitti::CamToCamCalibration Kitti20110926CamToCam(int width, int height) {
  struct {
    std::string cam_calib_time;
    double corner_dist;
    std::array<Block, 4> cameras;
  } c;
  c.cam_calib_time = "09-Jan-2012 13:57:47";
  c.corner_dist = 9.950000e-02;
  const std::array<double, 2> raw_size = {1.392000e+03, 5.120000e+02};
  const std::array<double, 2> rect_size = {1.242000e+03, 3.750000e+02};
  const std::array<double, 9> identity = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  c.cameras[0] = {raw_size,
                  {9.842439e+02, 0, 6.900000e+02, 0, 9.808141e+02, 2.331966e+02, 0, 0, 1},
                  {-3.728755e-01, 2.037299e-01, 2.219027e-03, 1.383707e-03, -7.233722e-02},
                  identity,
                  {2.573699e-16, -1.059758e-16, 1.614870e-16},
                  rect_size,
                  {9.999239e-01, 9.837760e-03, -7.445048e-03, -9.869795e-03, 9.999421e-01, -4.278459e-03,
                   7.402527e-03, 4.351614e-03, 9.999631e-01},
                  {7.215377e+02, 0, 6.095593e+02, 0, 0, 7.215377e+02, 1.728540e+02, 0, 0, 0, 1, 0}};
  c.cameras[1] = {raw_size,
                  {9.895267e+02, 0, 7.020000e+02, 0, 9.878386e+02, 2.455590e+02, 0, 0, 1},
                  {-3.644661e-01, 1.790019e-01, 1.148107e-03, -6.298563e-04, -5.314062e-02},
                  {9.993513e-01, 1.860866e-02, -3.083487e-02, -1.887662e-02, 9.997863e-01, -8.421873e-03,
                   3.067156e-02, 8.998467e-03, 9.994890e-01},
                  {-5.370000e-01, 4.822061e-03, -1.252488e-02},
                  rect_size,
                  {9.996878e-01, -8.976826e-03, 2.331651e-02, 8.876121e-03, 9.999508e-01, 4.418952e-03,
                   -2.335503e-02, -4.210612e-03, 9.997184e-01},
                  {7.215377e+02, 0, 6.095593e+02, -3.875744e+02, 0, 7.215377e+02, 1.728540e+02, 0, 0, 0, 1, 0}};
  c.cameras[2] = {raw_size,
                  {9.597910e+02, 0, 6.960217e+02, 0, 9.569251e+02, 2.241806e+02, 0, 0, 1},
                  {-3.691481e-01, 1.968681e-01, 1.353473e-03, 5.677587e-04, -6.770705e-02},
                  {9.999758e-01, -5.267463e-03, -4.552439e-03, 5.251945e-03, 9.999804e-01, -3.413835e-03,
                   4.570332e-03, 3.389843e-03, 9.999838e-01},
                  {5.956621e-02, 2.900141e-04, 2.577209e-03},
                  rect_size,
                  {9.998817e-01, 1.511453e-02, -2.841595e-03, -1.511724e-02, 9.998853e-01, -9.338510e-04,
                   2.827154e-03, 9.766976e-04, 9.999955e-01},
                  {7.215377e+02, 0, 6.095593e+02, 4.485728e+01, 0, 7.215377e+02, 1.728540e+02, 2.163791e-01,
                   0, 0, 1, 2.745884e-03}};
  c.cameras[3] = {raw_size,
                  {9.037596e+02, 0, 6.957519e+02, 0, 9.019653e+02, 2.242509e+02, 0, 0, 1},
                  {-3.639558e-01, 1.788651e-01, 6.029694e-04, -3.922424e-04, -5.382460e-02},
                  {9.995599e-01, 1.699522e-02, -2.431313e-02, -1.704422e-02, 9.998531e-01, -1.809756e-03,
                   2.427880e-02, 2.223358e-03, 9.997028e-01},
                  {-4.731050e-01, 5.551470e-03, -5.250882e-03},
                  rect_size,
                  {9.998321e-01, -7.193136e-03, 1.685599e-02, 7.232804e-03, 9.999712e-01, -2.293585e-03,
                   -1.683901e-02, 2.415116e-03, 9.998553e-01},
                  {7.215377e+02, 0, 6.095593e+02, -3.395242e+02, 0, 7.215377e+02, 1.728540e+02, 2.199936e+00,
                   0, 0, 1, 2.729905e-03}};

  if (width != kKittiWidth || height != kKittiHeight) {
    const double sx = static_cast<double>(width) / kKittiWidth;
    const double sy = static_cast<double>(height) / kKittiHeight;
    for (Block& cam : c.cameras) {
      std::array<double, 12>& P = cam.P_rect;
      for (int j = 0; j < 4; ++j) {
        P[j] = sx * P[j] + 0.5 * (1.0 - sx) * P[8 + j];
        P[4 + j] = sy * P[4 + j] + 0.5 * (1.0 - sy) * P[8 + j];
      }
      cam.S_rect = {static_cast<double>(width), static_cast<double>(height)};
    }
  }
  kitti::CamToCamCalibration out;
  out.calib_time = c.cam_calib_time;
  out.corner_dist = c.corner_dist;
  for (int k = 0; k < 4; ++k) {
    const Block& b = c.cameras[k];
    kitti::CameraCalibration& cam = out.cameras[k];
    cam.S = FromRows<2, 1>(b.S.data());
    cam.K = FromRows<3, 3>(b.K.data());
    cam.D = FromRows<5, 1>(b.D.data());
    cam.R = FromRows<3, 3>(b.R.data());
    cam.T = FromRows<3, 1>(b.T.data());
    cam.S_rect = FromRows<2, 1>(b.S_rect.data());
    cam.R_rect = FromRows<3, 3>(b.R_rect.data());
    cam.P_rect = FromRows<3, 4>(b.P_rect.data());
  }
  return out;
}

kitti::VeloToCamCalibration Kitti20110926VeloToCam() {
  kitti::VeloToCamCalibration v;
  v.calib_time = "15-Mar-2012 11:37:16";
  const double R[9] = {7.533745e-03, -9.999714e-01, -6.166020e-04, 1.480249e-02, 7.280733e-04,
                       -9.998902e-01, 9.998621e-01, 7.523790e-03, 1.480755e-02};
  v.R = FromRows<3, 3>(R);
  v.T = {-4.069766e-03, -7.631618e-02, -2.717806e-01};
  v.delta_f = {0.0, 0.0};
  v.delta_c = {0.0, 0.0};
  return v;
}

RectifiedCamera CameraFromProjection(const kitti::Matrix34d& P, int width, int height) {
  RectifiedCamera cam;
  cam.fx = P(0, 0);
  cam.fy = P(1, 1);
  cam.cx = P(0, 2);
  cam.cy = P(1, 2);
  cam.tz = P(2, 3);
  const double tx = (P(0, 3) - cam.cx * cam.tz) / cam.fx;
  const double ty = (P(1, 3) - cam.cy * cam.tz) / cam.fy;
  cam.centre = {-tx, -ty, -cam.tz};
  cam.width = width;
  cam.height = height;
  return cam;
}

Rigid VelodyneToRectified(const kitti::CamToCamCalibration& cam_to_cam,
                          const kitti::VeloToCamCalibration& velo_to_cam) {
  Rigid velo_to_cam_rigid;
  Mat3 rect;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      velo_to_cam_rigid.R.m[i][j] = velo_to_cam.R(i, j);
      rect.m[i][j] = cam_to_cam.cameras[0].R_rect(i, j);
    }
  velo_to_cam_rigid.t = {velo_to_cam.T(0), velo_to_cam.T(1), velo_to_cam.T(2)};
  return Rigid{rect, {0, 0, 0}} * velo_to_cam_rigid;
}

}  // namespace world
}  // namespace zdepth
