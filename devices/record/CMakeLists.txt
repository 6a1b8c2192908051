# devices/record: the MCAP recording format (own code from the public spec), the session
# recorder, and the replay devices that present recorded streams as the devices they came from.
cave_module(record
  SOURCES
    src/bytes.cpp
    src/chunk_codec.cpp
    src/crc32.cpp
    src/mcap_writer.cpp
    src/mcap_reader.cpp
    src/sample_codec.cpp
    src/session_recorder.cpp
    src/replay.cpp
    src/step_log.cpp
    src/mcap_rewrite.cpp
    src/foxglove.cpp
    src/attachment_files.cpp
    src/ring_recorder.cpp
  PUBLIC_DEPS cave::core cave::hal
  PRIVATE_DEPS PkgConfig::zstd PkgConfig::lz4)
