# Finds the OpenCV 4 modules mbtrack uses from Debian's per-module -dev packages
# (libopencv-core-dev, ...). Debian ships OpenCVConfig.cmake only in the libopencv-dev meta
# package, which drags in Qt, VTK and MPI; this finder avoids that.
# Defines imported targets OpenCV::<module> for each requested component.
find_path(OpenCVModules_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(OpenCVModules_FOUND TRUE)
foreach(module IN LISTS OpenCVModules_FIND_COMPONENTS)
  find_library(OpenCVModules_${module}_LIBRARY NAMES opencv_${module})
  if(OpenCVModules_${module}_LIBRARY AND OpenCVModules_INCLUDE_DIR)
    if(NOT TARGET OpenCV::${module})
      add_library(OpenCV::${module} UNKNOWN IMPORTED)
      set_target_properties(OpenCV::${module} PROPERTIES
        IMPORTED_LOCATION "${OpenCVModules_${module}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${OpenCVModules_INCLUDE_DIR}")
    endif()
  else()
    set(OpenCVModules_FOUND FALSE)
    list(APPEND OpenCVModules_MISSING opencv_${module})
  endif()
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVModules
  REQUIRED_VARS OpenCVModules_INCLUDE_DIR OpenCVModules_FOUND
  REASON_FAILURE_MESSAGE "missing ${OpenCVModules_MISSING} (run scripts/install_deps.sh)")
