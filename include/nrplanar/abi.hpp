/// @file abi.hpp
/// The ABI tag of nrplanar: every public symbol lives in the inline namespace nrplanar::NRPLANAR_ABI, named after
/// what changes the layout and the code of Eigen's fixed-size types, EIGEN_MAX_STATIC_ALIGN_BYTES and the
/// vectorisation level (for example nrplanar::abi_avx2_a32 under -march=native on an AVX2 machine, abi_sse_a16
/// with the x86-64 defaults).
///
/// Why: Model<double, 4> or Data<double> hold fixed-size Eigen members whose alignment and offsets follow the
/// compiler flags. Two translation units built with different flags would otherwise define the same inline
/// functions on different layouts (a one-definition-rule violation that crashes at run time). With the tag, each
/// set of flags has its own symbols: header-only use from any mix of translation units just works, and a function
/// of yours that passes nrplanar types between units built with different flags fails to link, with the tag in
/// the missing symbol's name. Then build those units with the same -march / EIGEN_MAX_ALIGN_BYTES flags.
#pragma once

#include <Eigen/Core>

/// \cond NRPLANAR_ABI_INTERNALS
#if defined(EIGEN_VECTORIZE_AVX512)
#define NRPLANAR_ABI_ISA avx512
#elif defined(EIGEN_VECTORIZE_AVX2)
#define NRPLANAR_ABI_ISA avx2
#elif defined(EIGEN_VECTORIZE_AVX)
#define NRPLANAR_ABI_ISA avx
#elif defined(EIGEN_VECTORIZE_SSE)
#define NRPLANAR_ABI_ISA sse
#elif defined(EIGEN_VECTORIZE_NEON)
#define NRPLANAR_ABI_ISA neon
#elif defined(EIGEN_VECTORIZE)
#define NRPLANAR_ABI_ISA simd
#else
#define NRPLANAR_ABI_ISA scalar
#endif
#define NRPLANAR_ABI_JOIN2(isa, align) abi_##isa##_a##align
#define NRPLANAR_ABI_JOIN(isa, align) NRPLANAR_ABI_JOIN2(isa, align)
/// \endcond

/// The name of the inline namespace that holds nrplanar's symbols for the current flags: abi_<isa>_a<bytes>.
#define NRPLANAR_ABI NRPLANAR_ABI_JOIN(NRPLANAR_ABI_ISA, EIGEN_MAX_STATIC_ALIGN_BYTES)

/// \cond NRPLANAR_ABI_INTERNALS
#define NRPLANAR_ABI_STRINGIFY2(x) #x
#define NRPLANAR_ABI_STRINGIFY(x) NRPLANAR_ABI_STRINGIFY2(x)
/// \endcond

namespace nrplanar {
inline namespace NRPLANAR_ABI {
/// The ABI tag of this translation unit, e.g. "abi_avx2_a32": what a link error about nrplanar symbols names.
inline constexpr const char* abi_tag = NRPLANAR_ABI_STRINGIFY(NRPLANAR_ABI);
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
