// What the SIMD tests check per ISA beyond the kernel tables (kdpack/kernels.hpp): the xsimd
// 8.1 shims, and the watertight ray preparation the kernels use internally. Defined in the TU
// generated per ISA from isa_checks.cpp.in (cmake/KdpackIsa.cmake); no xsimd here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kdpack/isa.hpp"
#include "kdpack/packet.hpp"

namespace kdpack::test {

/// Every failed check of simd/shims.hpp on SIMD ISA I (shims_checks.hpp).
template <Isa I>
std::vector<std::string> shim_failures();
template <>
std::vector<std::string> shim_failures<Isa::sse4>();
template <>
std::vector<std::string> shim_failures<Isa::avx2>();
template <>
std::vector<std::string> shim_failures<Isa::avx512>();

/// The prepared rays of a packet as memory rows (for comparing prepare_watertight).
template <int W>
struct PreparedRows {
    float sx[W], sy[W], sz[W], tmin[W], tmax[W];
    std::uint32_t kx[W], ky[W], kz[W];
};

/// simd::prepare_watertight of every lane of `rays` on the SIMD ISA of width W, as rows.
template <int W>
void prepare_watertight_rows(const RayPacket<W>& rays, PreparedRows<W>& out);
template <>
void prepare_watertight_rows<4>(const RayPacket<4>&, PreparedRows<4>&);
template <>
void prepare_watertight_rows<8>(const RayPacket<8>&, PreparedRows<8>&);
template <>
void prepare_watertight_rows<16>(const RayPacket<16>&, PreparedRows<16>&);

} // namespace kdpack::test
