# devices/kinect: the Kinect v1 over libusb -- its motor, LED and accelerometer (control
# transfers on 045e:02b0) -- and the USB topology and bandwidth planner (cave usb-plan),
# the paper's open problem of devices exhausting a bus.
cave_module(kinect
  SOURCES
    src/usb_topology.cpp
    src/usb_enumerate.cpp
    src/kinect_motor.cpp
  PUBLIC_DEPS cave::hal
  PRIVATE_DEPS PkgConfig::libusb)
