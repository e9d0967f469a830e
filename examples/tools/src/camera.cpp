#include "kdpack_tools/camera.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "kdpack/error.hpp"

namespace kdpack::tools {

namespace {

struct TableEntry {
    std::string_view stem; ///< exact stem, or a prefix when it ends in '*'
    View view;
};

// Eye, look-at, vertical fov. Derived from each scene's bounds (../shared/scenes/README.md),
// then adjusted by looking at depth renders (docs/scenes.md shows them).
const std::array<TableEntry, 9> kTable{{
    // Side view of the bunny, a little above.
    {"bunny", {{-0.02f, 0.13f, 0.24f}, {-0.017f, 0.105f, 0.0f}, 45.0f}},
    {"stanford-bunny", {{-0.02f, 0.13f, 0.24f}, {-0.017f, 0.105f, 0.0f}, 45.0f}},
    // Inside the atrium at its west end, looking east along the colonnades, slightly up.
    {"sponza-dabrovic", {{-13.5f, 2.2f, 0.0f}, {10.0f, 5.5f, 0.0f}, 65.0f}},
    // In the nave, near one end at eye height above the floor, looking down the nave.
    {"sibenik", {{-16.0f, -11.0f, 0.0f}, {10.0f, -8.0f, 0.0f}, 65.0f}},
    // Inside the room from a corner, above the chairs, looking across the table.
    {"conference", {{1550.0f, 420.0f, 550.0f}, {300.0f, 120.0f, -300.0f}, 65.0f}},
    // Every resolution of the dragon: its side, seen from the front-right.
    {"dragon*", {{0.05f, 0.16f, 0.27f}, {-0.006f, 0.12f, 0.0f}, 45.0f}},
    {"teapot", {{1.7f, 3.4f, 6.0f}, {0.2f, 1.4f, 0.0f}, 45.0f}},
    // The classic Cornell camera: through the open side (z = 0), 39.3 degrees.
    {"cornell_box", {{278.0f, 273.0f, -800.0f}, {278.0f, 273.0f, 0.0f}, 39.3f}},
    // Inside the default scene's room, looking over the hills at the spheres.
    {"default", {{-9.0f, 5.5f, 9.0f}, {1.0f, 0.8f, -1.0f}, 60.0f}},
}};

bool matches(std::string_view key, std::string_view stem) {
    if (key.ends_with('*')) return stem.starts_with(key.substr(0, key.size() - 1));
    return key == stem;
}

constexpr float kDegree = std::numbers::pi_v<float> / 180.0f;

} // namespace

std::optional<View> table_view(std::string_view stem) {
    for (const TableEntry& e : kTable)
        if (matches(e.stem, stem)) return e.view;
    return std::nullopt;
}

View view_for(std::string_view stem, const Box3& bounds) {
    if (auto v = table_view(stem)) return *v;
    View v;
    if (bounds.empty()) {
        v.eye = {0.0f, 0.0f, 3.0f};
        return v;
    }
    v.look_at = bounds.center();
    // The nearest eye on the ray from the centre along `back` that sees all 8 corners within
    // kFill of the half field of view, vertically and horizontally (a square image; a wider
    // one sees more): corner p, at depth D - dot(p, back) in front of an eye at distance D,
    // needs D >= dot(p, back) + max(|p.right|, |p.up|) / (kFill tan(fov / 2)).
    constexpr float kFill = 0.9f;
    const Vec3 back = normalize(Vec3{0.45f, 0.35f, 1.0f});
    const Vec3 right = normalize(cross(-back, v.up));
    const Vec3 up = cross(right, -back);
    const float slope = kFill * std::tan(0.5f * v.vfov_deg * kDegree);
    const float extent = std::max(0.5f * length(bounds.diagonal()), 1e-6f);
    float distance = 0.0f;
    for (int corner = 0; corner < 8; ++corner) {
        const Point3 c{corner & 1 ? bounds.hi.x : bounds.lo.x,
                       corner & 2 ? bounds.hi.y : bounds.lo.y,
                       corner & 4 ? bounds.hi.z : bounds.lo.z};
        const Vec3 p = c - v.look_at;
        const float lateral = std::max(std::abs(dot(p, right)), std::abs(dot(p, up)));
        distance = std::max(distance, dot(p, back) + lateral / slope);
    }
    v.eye = v.look_at + std::max(distance, extent) * back;
    return v;
}

View parse_view(std::string_view text) {
    std::array<float, 7> values{};
    std::size_t at = 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
        const std::size_t comma = i + 1 < values.size() ? text.find(',', at) : text.size();
        const std::string_view field =
            comma == std::string_view::npos ? std::string_view{} : text.substr(at, comma - at);
        const auto [end, ec] =
            std::from_chars(field.data(), field.data() + field.size(), values[i]);
        if (field.empty() || ec != std::errc{} || end != field.data() + field.size() ||
            !std::isfinite(values[i]))
            throw Error(ErrorCode::invalid_argument,
                        "--camera expects ex,ey,ez,lx,ly,lz,fov (7 numbers), got '" +
                            std::string(text) + "'");
        at = comma + 1;
    }
    View v{{values[0], values[1], values[2]}, {values[3], values[4], values[5]}, values[6]};
    PinholeCamera check(v, 1.0f); // throws for a degenerate view
    (void)check;
    return v;
}

std::string describe(const View& v) {
    char text[160];
    std::snprintf(text, sizeof text, "eye (%g, %g, %g) -> look-at (%g, %g, %g), fov %g", v.eye.x,
                  v.eye.y, v.eye.z, v.look_at.x, v.look_at.y, v.look_at.z, v.vfov_deg);
    return text;
}

std::string to_argument(const View& v) {
    char text[160];
    std::snprintf(text, sizeof text, "%g,%g,%g,%g,%g,%g,%g", v.eye.x, v.eye.y, v.eye.z, v.look_at.x,
                  v.look_at.y, v.look_at.z, v.vfov_deg);
    return text;
}

PinholeCamera::PinholeCamera(const View& view, float aspect) : eye_(view.eye) {
    const Vec3 forward = view.look_at - view.eye;
    if (!(length_squared(forward) > 0.0f))
        throw Error(ErrorCode::invalid_argument, "camera: eye and look-at point coincide");
    if (!(view.vfov_deg > 0.0f && view.vfov_deg < 180.0f))
        throw Error(ErrorCode::invalid_argument,
                    "camera: vertical fov must be in (0, 180) degrees");
    if (!(aspect > 0.0f) || !std::isfinite(aspect))
        throw Error(ErrorCode::invalid_argument, "camera: aspect ratio must be positive");
    forward_ = normalize(forward);
    const Vec3 side = cross(forward_, view.up);
    if (!(length(side) > 1e-6f * length(view.up)))
        throw Error(ErrorCode::invalid_argument, "camera: up is parallel to the view direction");
    const Vec3 right = normalize(side);
    const Vec3 up = cross(right, forward_);
    const float half_height = std::tan(0.5f * view.vfov_deg * kDegree);
    half_up_ = half_height * up;
    half_right_ = (half_height * aspect) * right;
}

Ray PinholeCamera::ray(float sx, float sy) const {
    const Vec3 d = forward_ + (2.0f * sx - 1.0f) * half_right_ + (1.0f - 2.0f * sy) * half_up_;
    return Ray::half_line(eye_, normalize(d));
}

std::vector<Ray> PinholeCamera::primary_rays(std::size_t width, std::size_t height) const {
    std::vector<Ray> rays;
    rays.reserve(width * height);
    for (std::size_t y = 0; y < height; ++y)
        for (std::size_t x = 0; x < width; ++x)
            rays.push_back(pixel_ray(x, y, width, height));
    return rays;
}

} // namespace kdpack::tools
