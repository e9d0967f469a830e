// Instruction-set selection at run time.
//
// Kernels are compiled once per ISA in their own translation units (kernels/src/isa_*.cpp);
// this header decides which of them this process may run. The CPU's feature bits are read
// with CPUID, and the OS's support for the wider register state is checked in XCR0 (xsimd 8.1
// does not check it). The environment variable KDPACK_ISA=scalar|sse4|avx2|avx512 forces a
// lower ISA for tests and benchmarks.
#pragma once

#include <optional>
#include <string_view>

namespace kdpack {

/// Instruction sets with a kernel build, in increasing order of width.
/// SIMD widths: sse4 = 4, avx2 (+FMA) = 8, avx512 (F/DQ/BW/VL) = 16 float lanes.
enum class Isa : int { scalar = 0, sse4 = 1, avx2 = 2, avx512 = 3 };

inline constexpr Isa kAllIsas[] = {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512};

/// "scalar", "sse4", "avx2" or "avx512"; "unknown" for a value outside the enum.
std::string_view isa_name(Isa isa) noexcept;
/// Inverse of isa_name; nullopt for anything else.
std::optional<Isa> parse_isa(std::string_view name) noexcept;
/// Float lanes of the ISA's native batch (1 for scalar).
int isa_width(Isa isa) noexcept;
/// Whether both the CPU and the OS support `isa` (false for a value outside the enum).
bool isa_supported(Isa isa) noexcept;
/// The widest supported ISA.
Isa best_isa() noexcept;
/// best_isa(), or the one KDPACK_ISA names. Throws kdpack::Error (unsupported_isa) when the
/// variable names an unknown ISA or one this machine cannot run; the message says
/// "KDPACK_ISA=<value>" and lists the values accepted.
Isa selected_isa();
/// Throws kdpack::Error: invalid_argument for a value outside the enum ("ISA value 7 (not a
/// kdpack::Isa)"), unsupported_isa when !isa_supported(isa).
void require_isa(Isa isa);

} // namespace kdpack
