# Finds the OpenCV modules the project uses (core, imgproc, imgcodecs, ml).
#
# Debian ships OpenCV's CMake config only in the big libopencv-dev package; the
# per-module -dev packages are much lighter, so this module finds those by hand
# and falls back to OpenCV's own config when it is there.
# Defines the imported target OpenCVParts::OpenCVParts.

find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs ml)
if(OpenCV_FOUND)
  add_library(OpenCVParts::OpenCVParts INTERFACE IMPORTED)
  target_include_directories(OpenCVParts::OpenCVParts INTERFACE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(OpenCVParts::OpenCVParts INTERFACE ${OpenCV_LIBS})
  set(OpenCVParts_FOUND TRUE)
  return()
endif()

find_path(OpenCVParts_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(_opencv_parts_libs)
foreach(module core imgproc imgcodecs ml)
  find_library(OpenCVParts_${module}_LIBRARY NAMES opencv_${module})
  list(APPEND _opencv_parts_libs ${OpenCVParts_${module}_LIBRARY})
  list(APPEND _opencv_parts_vars OpenCVParts_${module}_LIBRARY)
endforeach()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVParts
  REQUIRED_VARS OpenCVParts_INCLUDE_DIR ${_opencv_parts_vars})

if(OpenCVParts_FOUND AND NOT TARGET OpenCVParts::OpenCVParts)
  add_library(OpenCVParts::OpenCVParts INTERFACE IMPORTED)
  target_include_directories(OpenCVParts::OpenCVParts INTERFACE ${OpenCVParts_INCLUDE_DIR})
  target_link_libraries(OpenCVParts::OpenCVParts INTERFACE ${_opencv_parts_libs})
endif()
