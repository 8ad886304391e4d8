// hd.h - the one macro that lets an element function compile for host and device.
#pragma once

#if defined(__CUDACC__)
#define TC_HD __host__ __device__
#define TC_INLINE __forceinline__
#else
#define TC_HD
#define TC_INLINE inline
#endif
