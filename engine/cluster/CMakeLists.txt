# engine/cluster: rendering one display rig on several machines with Open MPI -- the
# frame packet (a frame's render state, delta-coded and zstd-compressed), the screens each
# rank draws, and the MPI link (broadcast, swap barrier, timings). docs/cluster.md.
# The C API from C++ (the deprecated MPI C++ bindings stay out).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(zstd REQUIRED IMPORTED_TARGET libzstd)

cave_module(cluster
  SOURCES
    src/frame_packet.cpp
    src/screen_assignment.cpp
    src/mpi_link.cpp
  PUBLIC_DEPS cave::core cave::display cave::render
  PRIVATE_DEPS PkgConfig::zstd MPI::MPI_CXX)
