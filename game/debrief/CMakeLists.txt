# game/debrief: `cave debrief` -- a recording replayed with snapshots of its simulation
# every few seconds (forked processes, each parked at its frame), so that the console's
# page can seek to any moment and see its state and its walls.
cave_module(debrief
  SOURCES
    src/debrief_backend.cpp
    src/debrief_link.cpp
    src/debrief_replay.cpp
    src/replay_worker.cpp
  PUBLIC_DEPS cave::console cave::render cave::core
  PRIVATE_DEPS cave::run cave::session cave::play)
