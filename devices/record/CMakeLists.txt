# devices/record: the MCAP recording format (own code from the public spec), the recorder
# and the replay sources that present recorded streams as the devices they came from.
cave_module(record
  SOURCES
    src/bytes.cpp
    src/crc32.cpp
    src/mcap_writer.cpp
    src/mcap_reader.cpp
  PUBLIC_DEPS cave::core
  PRIVATE_DEPS PkgConfig::zstd)
