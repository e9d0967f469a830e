// The pinhole camera of the primary-ray workload and the table of views that look into each
// shared scene (the Sponza atrium, the conference room, the Sibenik nave, ...). The views were
// set from the bounds in ../shared/scenes/README.md and checked by eye on depth images
// (kdpack-views, docs/scenes.md). y is up in every shared scene.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kdpack/box.hpp"
#include "kdpack/ray.hpp"

namespace kdpack::tools {

/// Where a camera is and what it looks at; `vfov_deg` is the vertical field of view.
struct View {
    Point3 eye;
    Point3 look_at;
    float vfov_deg = 60.0f;
    Vec3 up{0.0f, 1.0f, 0.0f};
};

/// The table entry for a scene by file stem ("conference", "dragon_res2", "default", ...):
/// bunny, sponza-dabrovic, sibenik, conference, dragon* (every resolution), teapot,
/// cornell_box, default. nullopt for other names.
std::optional<View> table_view(std::string_view stem);

/// table_view(stem), or for an unknown scene a view from the front-right-above (y up) that
/// frames `bounds`: looking at its centre from the nearest distance at which all 8 corners of
/// the box lie within 90 % of the half field of view of a square image (a wider image shows
/// more around it), never inside the box.
View view_for(std::string_view stem, const Box3& bounds);

/// Parses a --camera override "ex,ey,ez,lx,ly,lz,fov" (eye, look-at point, vertical fov in
/// degrees). Throws kdpack::Error (invalid_argument) on anything else.
View parse_view(std::string_view text);

/// "eye (x, y, z) -> look-at (x, y, z), fov f" for logs; parse_view's format is
/// to_argument().
std::string describe(const View& view);
/// The view as a --camera argument, "ex,ey,ez,lx,ly,lz,fov".
std::string to_argument(const View& view);

/// A pinhole camera. Image coordinates: x to the right, y downwards, pixel (0, 0) top left.
class PinholeCamera {
  public:
    /// Throws kdpack::Error (invalid_argument) when eye == look_at, up is parallel to the
    /// viewing direction, the fov is not in (0, 180) or aspect (width / height) is not > 0.
    PinholeCamera(const View& view, float aspect);

    /// The ray through film position (sx, sy) in [0, 1]^2: origin at the eye, unit direction,
    /// window [0, inf).
    Ray ray(float sx, float sy) const;
    /// The ray through the centre of pixel (px, py) of a width x height image.
    Ray pixel_ray(std::size_t px, std::size_t py, std::size_t width, std::size_t height) const {
        return ray((static_cast<float>(px) + 0.5f) / static_cast<float>(width),
                   (static_cast<float>(py) + 0.5f) / static_cast<float>(height));
    }
    /// width * height rays through pixel centres, row by row (ray y * width + x).
    std::vector<Ray> primary_rays(std::size_t width, std::size_t height) const;

    Point3 eye() const { return eye_; }
    Vec3 forward() const { return forward_; }

  private:
    Point3 eye_;
    Vec3 forward_;              // unit
    Vec3 half_right_, half_up_; // the film's half extents at distance 1 from the eye
};

} // namespace kdpack::tools
