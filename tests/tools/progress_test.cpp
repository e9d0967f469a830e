// Progress on stderr in its two forms: kdpack-bench's step lines and kdpack-render's bar,
// which a quick job never draws and a longer one erases again; disabled, it prints nothing.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "kdpack_tools/progress.hpp"

namespace kdpack::tools {
namespace {

using ::testing::internal::CaptureStderr;
using ::testing::internal::GetCapturedStderr;

TEST(Progress, StepIsOneLineWithTheSecondsSinceConstruction) {
    const Progress progress(true);
    CaptureStderr();
    progress.step("scene: loading x.ply");
    const std::string out = GetCapturedStderr();
    // "[%7.1f s] what": the seconds right-aligned in 7 columns, here well under one.
    ASSERT_EQ(out.size(), 12 + std::string("scene: loading x.ply\n").size()) << out;
    EXPECT_EQ(out.substr(0, 5), "[    ") << out;
    EXPECT_LT(std::stod(out.substr(1, 7)), 1.0) << out;
    EXPECT_EQ(out.substr(8), " s] scene: loading x.ply\n");
}

TEST(Progress, DisabledPrintsNothing) {
    CaptureStderr();
    {
        const Progress steps(false);
        steps.step("never shown");
        Progress bar("kdpack", 2, false);
        std::this_thread::sleep_for(std::chrono::milliseconds(1100));
        bar.advance();
        bar.advance();
    }
    EXPECT_EQ(GetCapturedStderr(), "");
}

TEST(Progress, QuickBarPrintsNothing) {
    CaptureStderr();
    {
        Progress bar("kdpack", 100, true);
        for (int i = 0; i < 100; ++i)
            bar.advance();
    }
    EXPECT_EQ(GetCapturedStderr(), "");
}

TEST(Progress, BarAfterASecondIsDrawnAndErased) {
    CaptureStderr();
    {
        Progress bar("embree", 4, true);
        std::this_thread::sleep_for(std::chrono::milliseconds(1100));
        bar.advance(); // 1 of 4: a quarter of the 40 columns
    }
    const std::string out = GetCapturedStderr();
    const std::string drawn = "\rembree [==========" + std::string(30, ' ') + "]  25% ";
    ASSERT_EQ(out.substr(0, drawn.size()), drawn) << out;
    // The destructor erases the bar: a carriage return, 80 blanks, a carriage return.
    const std::string erased = "\r" + std::string(80, ' ') + "\r";
    ASSERT_GE(out.size(), erased.size());
    EXPECT_EQ(out.substr(out.size() - erased.size()), erased);
}

} // namespace
} // namespace kdpack::tools
