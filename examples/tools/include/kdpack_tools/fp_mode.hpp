// Floating-point mode of tracing threads. Embree recommends flush-to-zero (FTZ) and
// denormals-are-zero (DAZ) in every thread that traces, and ../shared/EMBREE_NOTES.md sets
// them for both engines so that neither pays for denormal arithmetic and the other does not.
// MXCSR is per thread: call enable_ftz_daz() at the start of each tracing thread or task.
#pragma once

#include <pmmintrin.h>
#include <xmmintrin.h>

namespace kdpack::tools {

/// Sets FTZ and DAZ in the calling thread's MXCSR.
inline void enable_ftz_daz() {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

/// Whether both FTZ and DAZ are set in the calling thread.
inline bool ftz_daz_enabled() {
    return _MM_GET_FLUSH_ZERO_MODE() == _MM_FLUSH_ZERO_ON &&
           _MM_GET_DENORMALS_ZERO_MODE() == _MM_DENORMALS_ZERO_ON;
}

} // namespace kdpack::tools
