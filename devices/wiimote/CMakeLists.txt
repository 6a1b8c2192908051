# devices/wiimote: the Wii remote (+ Nunchuk) on the extinguisher. The protocol is pure
# code over a transport interface; hidapi (hidraw) is one transport, the simulated remote
# another, and the same driver runs over both.
cave_module(wiimote
  SOURCES
    src/protocol.cpp
    src/calibration.cpp
    src/aim.cpp
    src/simulated_remote.cpp
    src/driver.cpp
    src/wiimote_device.cpp
    src/hidapi_transport.cpp
  PUBLIC_DEPS cave::hal
  PRIVATE_DEPS PkgConfig::hidapi)
