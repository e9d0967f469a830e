#include <gtest/gtest.h>

#include <cstdlib>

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

TEST(Isa, EnvironmentOverride) {
    ASSERT_EQ(setenv("KDPACK_ISA", "scalar", 1), 0);
    EXPECT_EQ(selected_isa(), Isa::scalar);
    ASSERT_EQ(setenv("KDPACK_ISA", "bogus", 1), 0);
    try {
        (void)selected_isa();
        FAIL() << "expected an error for an unknown ISA";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::unsupported_isa);
        EXPECT_NE(std::string(e.what()).find("bogus"), std::string::npos);
    }
    ASSERT_EQ(unsetenv("KDPACK_ISA"), 0);
    EXPECT_EQ(selected_isa(), best_isa());
}
