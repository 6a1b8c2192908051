# devices/tracker: 6-DOF optical trackers over the network. ART DTrack's UDP ASCII output
# ("6d" bodies: position in mm, rotation matrix) parsed by our own code from the protocol
# description, and a device that listens on its port and streams one body's pose -- the
# tracked checkerboard of Avetisyan et al.'s depth calibration, or any tracked target.
cave_module(tracker
  SOURCES
    src/dtrack_parser.cpp
    src/dtrack_device.cpp
  PUBLIC_DEPS cave::hal)
