# game/sim_devices: the synthetic depth camera (the engine rendering the CAVE and posed
# people with a Kinect's errors) and what runs on it -- the simulated Kinect device, the
# scripted sequences and their measurement, the depth calibration's board sweep. Devices
# like any other below the HAL's interface: the session cannot tell them from hardware.
cave_module(sim_devices
  SOURCES
    src/board_sweep_session.cpp
    src/depth_calibration.cpp
    src/depth_sequence_run.cpp
    src/depth_sequences.cpp
    src/synthetic_depth_camera.cpp
    src/synthetic_kinect_device.cpp
    src/synthetic_person.cpp
  PUBLIC_DEPS cave::hal cave::depth cave::record cave::render cave::scene
  PRIVATE_DEPS cave::visuals
)
