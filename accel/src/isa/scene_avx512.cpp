// AVX-512 F/DQ/BW/VL packet traversal (16-lane register packets) for 16-wide memory packets.
// Compiled with kdpack_isa_sources(avx512) and -ffp-contract=off (accel/CMakeLists.txt).
#include "kdpack/kd_packet_traversal.hpp"
#include "packet_tracer.hpp"

namespace kdpack::detail::avx512 {

using Arch = xsimd::avx512bw;

const PacketTracer<16> kTracer16 = make_packet_tracer<Arch, 16>(Isa::avx512);

} // namespace kdpack::detail::avx512
