// AVX2 + FMA packet traversal (8-lane register packets) for 8- and 16-wide memory packets.
// Compiled with kdpack_isa_sources(avx2) and -ffp-contract=off (accel/CMakeLists.txt).
#include "kdpack/kd_packet_traversal.hpp"
#include "packet_tracer.hpp"

namespace kdpack::detail::avx2 {

using Arch = xsimd::fma3<xsimd::avx2>;

const PacketTracer<8> kTracer8 = make_packet_tracer<Arch, 8>(Isa::avx2);
const PacketTracer<16> kTracer16 = make_packet_tracer<Arch, 16>(Isa::avx2);

} // namespace kdpack::detail::avx2
