#include <gtest/gtest.h>

#include <type_traits>

#include "kdpack/ray.hpp"
#include "kdpack/vec.hpp"

using namespace kdpack;

// "No point + point" is a compile-time property; check it stays that way.
template <class A, class B>
concept Addable = requires(A a, B b) {
    a + b;
};
static_assert(!Addable<Point3, Point3>);
static_assert(Addable<Point3, Vec3>);
static_assert(std::is_same_v<decltype(Point3{} - Point3{}), Vec3>);
static_assert(std::is_same_v<decltype(Point3{} + Vec3{}), Point3>);

TEST(Vec, AffineOperations) {
    const Point3 a{1, 2, 3}, b{4, 6, 8};
    EXPECT_EQ(b - a, (Vec3{3, 4, 5}));
    EXPECT_EQ(a + (b - a), b);
    EXPECT_EQ(lerp(a, b, 0.0f), a);
    EXPECT_EQ(lerp(a, b, 1.0f), b);
    EXPECT_EQ(affine(Point3{0, 0, 0}, Point3{1, 0, 0}, Point3{0, 1, 0}, 0.25f, 0.5f),
              (Point3{0.25f, 0.5f, 0}));
}

TEST(Vec, DotCrossDominant) {
    EXPECT_EQ(cross(Vec3{1, 0, 0}, Vec3{0, 1, 0}), (Vec3{0, 0, 1}));
    EXPECT_FLOAT_EQ(dot(Vec3{1, 2, 3}, Vec3{4, 5, 6}), 32.0f);
    EXPECT_EQ(dominant_axis(Vec3{0.1f, -3, 2}), 1);
    EXPECT_EQ(dominant_axis(Vec3{1, 1, 1}), 0); // ties go to the lower axis
    EXPECT_EQ(dominant_axis(Vec3{0, 1, -1}), 1);
}

TEST(Ray, DefaultsAndRanges) {
    const Ray r;
    EXPECT_EQ(r.origin, (Point3{0, 0, 0}));
    EXPECT_EQ(r.direction, (Vec3{0, 1, 0}));
    EXPECT_TRUE(r.contains(0.0f));
    EXPECT_TRUE(r.contains(1e30f));
    EXPECT_FALSE(r.contains(-1e-30f));

    const Ray s = Ray::segment({1, 1, 1}, {3, 1, 1});
    EXPECT_EQ(s.at(1.0f), (Point3{3, 1, 1}));
    EXPECT_TRUE(s.contains(1.0f));
    EXPECT_FALSE(s.contains(1.0001f));

    const Ray l = Ray::line({0, 0, 0}, {1, 0, 0});
    EXPECT_TRUE(l.contains(-1e30f));
    EXPECT_FALSE(l.contains(std::numeric_limits<float>::quiet_NaN()));
}

TEST(Interval, EmptyIncludesNaN) {
    EXPECT_TRUE(Interval{}.empty());
    EXPECT_FALSE((Interval{1, 2}.empty()));
    EXPECT_TRUE((Interval{std::numeric_limits<float>::quiet_NaN(), 2}.empty()));
}
