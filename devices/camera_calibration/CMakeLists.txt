# devices/camera_calibration: a camera's intrinsics and lens distortion from checkerboard
# images (OpenCV's corner finder and calibrateCamera, Zhang's method), and the lens model
# that undistorts pixels with them. OpenCV stays private: callers see plain data.
cave_module(camera_calibration
  SOURCES
    src/lens_model.cpp
    src/intrinsic_calibration.cpp
  PUBLIC_DEPS cave::core
  PRIVATE_DEPS OpenCV::calib3d OpenCV::imgproc OpenCV::core)
