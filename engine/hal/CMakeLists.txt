# engine/hal: samples, the device interface, the hub that runs devices and queues their
# samples for the simulation, the depth frame pool and the camera lens model, and the simulated devices.
cave_module(hal
  SOURCES
    src/sample.cpp
    src/lens_model.cpp
    src/sample_queue.cpp
    src/depth_frame_pool.cpp
    src/device_hub.cpp
    src/simulated_devices.cpp
  PUBLIC_DEPS cave::core)
