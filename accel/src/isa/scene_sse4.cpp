// SSE4.2 packet traversal (4-lane register packets) for 4-, 8- and 16-wide memory packets.
// Compiled with kdpack_isa_sources(sse4) and -ffp-contract=off (accel/CMakeLists.txt).
#include "kdpack/kd_packet_traversal.hpp"
#include "packet_tracer.hpp"

namespace kdpack::detail::sse4 {

using Arch = xsimd::sse4_2;

const PacketTracer<4> kTracer4 = make_packet_tracer<Arch, 4>(Isa::sse4);
const PacketTracer<8> kTracer8 = make_packet_tracer<Arch, 8>(Isa::sse4);
const PacketTracer<16> kTracer16 = make_packet_tracer<Arch, 16>(Isa::sse4);

} // namespace kdpack::detail::sse4
