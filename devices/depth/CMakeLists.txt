# devices/depth: depth cameras without their transports -- pixel formats (Y10B, Y16, Z16,
# millimetres) decoded into millimetre frames, the camera's pose in the CAVE, and the head
# tracker (background model, head-and-shoulders detection, One Euro filtering, hold then
# fade). Pure code over frames, so recorded and synthetic frames exercise exactly what a
# live camera does.
cave_module(depth
  SOURCES
    src/pixel_formats.cpp
    src/camera_pose.cpp
    src/background_model.cpp
    src/head_detector.cpp
    src/head_tracker.cpp
    src/sensor_model.cpp
    src/checkerboard.cpp
    src/correction_table.cpp
    src/calibration_sweep.cpp
    src/head_tracking_device.cpp
  PUBLIC_DEPS cave::hal)
