#pragma once
// What the CPU this process runs on can do, for code that picks a vector path at run time (the
// build targets baseline x86-64; a path for a wider instruction set is compiled with a target
// attribute and taken only where the CPU has it).

namespace sslrl {

// True if the CPU has AVX2 (x86-64 only; false elsewhere). Asked once.
inline bool cpu_has_avx2() {
#if defined(__x86_64__)
  static const bool yes = __builtin_cpu_supports("avx2") != 0;
  return yes;
#else
  return false;
#endif
}

}  // namespace sslrl
