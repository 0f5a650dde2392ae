# Finds the OpenCV modules the project uses, as imported targets:
#   OpenCVParts::OpenCVParts  core and imgproc
#   OpenCVParts::ml           the SVM
#   OpenCVParts::imgcodecs    JPEG decoding (slow to load: it pulls in GDAL
#                             and a hundred libraries, so only the server's
#                             image-handling code links it)
#
# Debian ships OpenCV's CMake config only in the big libopencv-dev package;
# the per-module -dev packages are much lighter, so this module finds those
# by hand.

find_path(OpenCVParts_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(_opencv_parts_vars)
foreach(module core imgproc imgcodecs ml)
  find_library(OpenCVParts_${module}_LIBRARY NAMES opencv_${module})
  list(APPEND _opencv_parts_vars OpenCVParts_${module}_LIBRARY)
endforeach()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVParts
  REQUIRED_VARS OpenCVParts_INCLUDE_DIR ${_opencv_parts_vars})

if(OpenCVParts_FOUND AND NOT TARGET OpenCVParts::OpenCVParts)
  add_library(OpenCVParts::OpenCVParts INTERFACE IMPORTED)
  target_include_directories(OpenCVParts::OpenCVParts INTERFACE ${OpenCVParts_INCLUDE_DIR})
  target_link_libraries(OpenCVParts::OpenCVParts INTERFACE
    ${OpenCVParts_core_LIBRARY} ${OpenCVParts_imgproc_LIBRARY})
  add_library(OpenCVParts::ml INTERFACE IMPORTED)
  target_link_libraries(OpenCVParts::ml INTERFACE OpenCVParts::OpenCVParts ${OpenCVParts_ml_LIBRARY})
  add_library(OpenCVParts::imgcodecs INTERFACE IMPORTED)
  target_link_libraries(OpenCVParts::imgcodecs INTERFACE
    OpenCVParts::OpenCVParts ${OpenCVParts_imgcodecs_LIBRARY})
endif()
