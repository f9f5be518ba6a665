#pragma once
// What the CPU the process runs on can do, for kernels chosen at run time.

#if defined(__x86_64__) && defined(__GNUC__)
#define SSS_HAVE_AVX2_KERNELS 1  // [[gnu::target("avx2")]] kernels are compiled in
#endif

namespace sss {

// True when the CPU has AVX2 (always false where no AVX2 kernel is compiled in).
inline bool HasAvx2() {
#ifdef SSS_HAVE_AVX2_KERNELS
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

}  // namespace sss
