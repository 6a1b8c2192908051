# devices/camera_calibration: a camera's intrinsics and lens distortion from checkerboard
# images (OpenCV's corner finder and calibrateCamera, Zhang's method), and the lens model
# (cave/hal/lens_model.hpp) they fill in. OpenCV stays private: callers see plain data.
cave_module(camera_calibration
  SOURCES
    src/intrinsic_calibration.cpp
  PUBLIC_DEPS cave::hal
  PRIVATE_DEPS OpenCV::calib3d OpenCV::imgproc OpenCV::core)
