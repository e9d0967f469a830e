#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "kdpack/error.hpp"
#include "kdpack/isa.hpp"

using namespace kdpack;

TEST(Isa, NamesRoundTrip) {
    for (Isa isa : kAllIsas)
        EXPECT_EQ(parse_isa(isa_name(isa)), isa);
    EXPECT_FALSE(parse_isa("avx1024").has_value());
}

TEST(Isa, ScalarAlwaysSupportedAndBestIsSupported) {
    EXPECT_TRUE(isa_supported(Isa::scalar));
    EXPECT_TRUE(isa_supported(best_isa()));
    // Support is monotone: an ISA implies all narrower ones.
    for (Isa isa : kAllIsas) {
        if (!isa_supported(isa)) continue;
        for (Isa lower : kAllIsas) {
            if (static_cast<int>(lower) < static_cast<int>(isa)) {
                EXPECT_TRUE(isa_supported(lower));
            }
        }
    }
}

/// The Error `f` throws, after checking its code.
template <class F>
std::string error_message(F&& f, ErrorCode code) {
    try {
        f();
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), code) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no kdpack::Error";
    return {};
}

TEST(Isa, EnvironmentOverride) {
    ASSERT_EQ(setenv("KDPACK_ISA", "scalar", 1), 0);
    EXPECT_EQ(selected_isa(), Isa::scalar);
    ASSERT_EQ(setenv("KDPACK_ISA", "bogus", 1), 0);
    // The message names the variable (the caller may not know it is set) and what it takes.
    const std::string message = error_message([] { selected_isa(); }, ErrorCode::unsupported_isa);
    EXPECT_NE(message.find("KDPACK_ISA=bogus"), std::string::npos) << message;
    EXPECT_NE(message.find("scalar, sse4, avx2, avx512"), std::string::npos) << message;
    for (Isa isa : kAllIsas) {
        if (isa_supported(isa)) continue; // only on a machine without it (not the AVX-512 VM)
        ASSERT_EQ(setenv("KDPACK_ISA", std::string(isa_name(isa)).c_str(), 1), 0);
        const std::string unsupported =
            error_message([] { selected_isa(); }, ErrorCode::unsupported_isa);
        EXPECT_NE(unsupported.find("KDPACK_ISA=" + std::string(isa_name(isa))), std::string::npos)
            << unsupported;
        EXPECT_NE(unsupported.find("accepted here: scalar"), std::string::npos) << unsupported;
    }
    ASSERT_EQ(unsetenv("KDPACK_ISA"), 0);
    EXPECT_EQ(selected_isa(), best_isa());
}

TEST(Isa, AValueOutsideTheEnumIsNamedAsSuch) {
    for (const int value : {7, -1, 4}) {
        const Isa isa = static_cast<Isa>(value);
        EXPECT_FALSE(isa_supported(isa)) << value;
        EXPECT_EQ(isa_name(isa), "unknown") << value;
        const std::string message =
            error_message([&] { require_isa(isa); }, ErrorCode::invalid_argument);
        EXPECT_NE(message.find("ISA value " + std::to_string(value) + " (not a kdpack::Isa)"),
                  std::string::npos)
            << message;
    }
}
