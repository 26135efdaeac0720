// For test binaries that open OpenNI2 devices, included by exactly one source file of each.
//
// OpenNI2 2.2 and its drivers leak small allocations (device infos, sensor lists, the file
// player's video modes): not ours to fix, but LeakSanitizer (scripts/test.sh's sanitizer run)
// would fail every such binary. This keeps OpenNI2 initialized for the whole process, so that its
// drivers stay loaded until the leak check and their allocations can be told by module, and
// suppresses leaks allocated inside OpenNI2 and its drivers. Needs MBTRACK_HAVE_OPENNI2.
#pragma once

#include <OpenNI.h>

namespace mbtrack::testing {

// OpenNiSource initializes and shuts down OpenNI2 per source; this extra reference is never
// released, so the drivers are not unloaded when the last source closes.
inline const bool kOpenNiKeptLoaded = openni::OpenNI::initialize() == openni::STATUS_OK;

}  // namespace mbtrack::testing

// LeakSanitizer reads this at start-up (a weak hook; unused without sanitizers).
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libOpenNI2.so\n"
         "leak:/OpenNI2/Drivers/\n";
}
