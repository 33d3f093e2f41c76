// The camera as the vision module projects into it: OpenCV's pinhole intrinsics with distortion
// (k1 k2 p1 p2 k3), the laser-to-camera extrinsics and the height of the scan plane. Measured by
// `ugvwatch calibrate-camera` / `calibrate-extrinsic`; the configuration's [calibration] section
// (docs/calibration.md).
#pragma once

#include <array>

namespace ugvwatch::vision {

// Extrinsics map a point from the laser frame (REP-103: x forward, y left, z up, metres) into the
// camera's optical frame (x right, y down, z forward): p_camera = rotation * p_laser + translation.
struct CameraGeometry {
  // Firefly MV, 752x480, 59 deg horizontal field of view: fx = 376 / tan(29.5 deg).
  double fx = 664.6;
  double fy = 664.6;
  double cx = 376.0;
  double cy = 240.0;
  double k1 = 0.0;
  double k2 = 0.0;
  double k3 = 0.0;
  double p1 = 0.0;
  double p2 = 0.0;
  // Row-major. The default is a camera looking along the laser's x axis, level with it.
  std::array<double, 9> rotation{0.0, -1.0, 0.0,   //
                                 0.0, 0.0,  -1.0,  //
                                 1.0, 0.0,  0.0};
  // The camera 0.10 m below the laser (the laser origin is 0.10 m "up", -y, in the camera frame).
  std::array<double, 3> translation{0.0, -0.10, 0.0};
  double mount_height = 0.70;  // laser scan plane above the ground, m (upper-leg height)
  friend bool operator==(const CameraGeometry&, const CameraGeometry&) = default;
};

}  // namespace ugvwatch::vision
