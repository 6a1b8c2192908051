# Every third-party dependency comes from a Debian package (tools/packages.txt).
find_package(nlohmann_json 3.11 REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
if(CAVE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
endif()
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(zstd REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(lz4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(hidapi REQUIRED IMPORTED_TARGET hidapi-hidraw)
pkg_check_modules(gpiod REQUIRED IMPORTED_TARGET libgpiod)
pkg_check_modules(libusb REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(libv4l2 REQUIRED IMPORTED_TARGET libv4l2)
pkg_check_modules(openni2 REQUIRED IMPORTED_TARGET libopenni2)
pkg_check_modules(sqlite3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(httplib REQUIRED IMPORTED_TARGET cpp-httplib)
# devices/camera_calibration: OpenCV's checkerboard detection and calibrateCamera, from the
# component packages (libopencv-{core,imgproc,calib3d}-dev; the libopencv-dev meta package
# with its CMake config would pull in Qt, VTK and more). Found by hand for that reason.
# The tests also hold our Gray-code decoding (engine/warp) against OpenCV's structured_light
# (libopencv-contrib-dev): an independent decoder of the same photographs.
find_path(OPENCV_INCLUDE_DIR opencv2/calib3d.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(part core imgproc calib3d structured_light)
  find_library(OPENCV_${part}_LIBRARY opencv_${part} REQUIRED)
  if(NOT TARGET OpenCV::${part})
    add_library(OpenCV::${part} UNKNOWN IMPORTED)
    set_target_properties(OpenCV::${part} PROPERTIES IMPORTED_LOCATION "${OPENCV_${part}_LIBRARY}"
                                                    INTERFACE_INCLUDE_DIRECTORIES "${OPENCV_INCLUDE_DIR}")
  endif()
endforeach()
