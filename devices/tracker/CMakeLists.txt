# devices/tracker: 6-DOF optical trackers over the network, each parsed by our own code from
# its protocol: ART DTrack's UDP ASCII output ("6d" bodies: position in mm, rotation matrix),
# OptiTrack Motive's NatNet (UDP, binary: rigid bodies, server info, model definitions) and
# VRPN's tracker messages (TCP, the client side of the connection). Each has a device that
# streams one body's pose in the CAVE frame (room_frame.hpp) -- the trainee's tracked glasses,
# the tracked checkerboard of Avetisyan et al.'s depth calibration, or any tracked target.
cave_module(tracker
  SOURCES
    src/room_frame.cpp
    src/dtrack_parser.cpp
    src/dtrack_device.cpp
    src/natnet_parser.cpp
    src/natnet_device.cpp
    src/vrpn_protocol.cpp
    src/vrpn_device.cpp
  PUBLIC_DEPS cave::hal)
