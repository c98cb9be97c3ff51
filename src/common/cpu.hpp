#pragma once
// What the CPU this process runs on can do, for code that picks a vector path at run time (the
// build targets baseline x86-64; a path for a wider instruction set is compiled with a target
// attribute and taken only where the CPU has it).

namespace sslrl {

// The widest vector instruction set a path may use, in order.
enum class VectorIsa : unsigned char {
  baseline,  // SSE2 on x86-64; the compiler's own code elsewhere
  avx2,      // 4 doubles
  avx512,    // AVX-512F: 8 doubles
};

// The widest the CPU has and the operating system saves (x86-64 only; baseline elsewhere).
// Asked once.
inline VectorIsa cpu_vector_isa() {
#if defined(__x86_64__)
  static const VectorIsa isa = __builtin_cpu_supports("avx512f") ? VectorIsa::avx512
                               : __builtin_cpu_supports("avx2")  ? VectorIsa::avx2
                                                                 : VectorIsa::baseline;
  return isa;
#else
  return VectorIsa::baseline;
#endif
}

inline bool cpu_has_avx2() { return cpu_vector_isa() >= VectorIsa::avx2; }

}  // namespace sslrl
