# game/export: `cave export --foxglove` -- a recording's device streams in Foxglove's
# schemas, with what the game made of them (events, fire, agent, crowd) from a replay.
cave_module(export
  SOURCES
    src/foxglove_session.cpp
  PUBLIC_DEPS cave::record cave::core
  PRIVATE_DEPS cave::run cave::session cave::play cave::depth)
