# engine/warp: the projectors' geometry correction and edge blend -- a warp map and a blend
# mask per screen, read from the project's JSON grid or a VESA MPCDI 2.0 export (mpcdi.xml,
# PFM warps, PNG alpha maps), applied on the CPU (the reference, cave warp-check) -- for the
# renderer's post pass and for camera-based calibration.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
pkg_check_modules(STB_WARP REQUIRED IMPORTED_TARGET stb)
cave_module(warp
  SOURCES
    src/correction.cpp
    src/correction_json.cpp
    src/pfm.cpp
    src/mpcdi.cpp
    src/structured_light.cpp
  PUBLIC_DEPS cave::display
  PRIVATE_DEPS PkgConfig::TINYXML2 PkgConfig::STB_WARP)
