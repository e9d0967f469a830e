// Where the point light goes for a view of any scene, and how bright it is. Looking at an
// object from outside its bounds (every unknown scan, the bunny, the dragons), the light sits
// above and behind the camera, to its left, so the visible side is lit and shadows fall
// behind and to the right of the object. Looking from inside the bounds (the room scenes'
// table views), a light behind the camera or under the top of the bounds could be outside the
// walls or above a vault: there it hangs above the middle of the view, half way up to the
// ceiling a probe ray finds (or to the top of the bounds where the probe escapes, as in the
// open atrium of Sponza).
//
// Its intensity makes the irradiance the same at every scene scale at a reference point:
// the look-at point for an outside view, the floor under the light (a second probe) for an
// inside one, since there the look-at point may be anywhere in the room.
#pragma once

#include "backend.hpp"
#include "kdpack/box.hpp"
#include "kdpack_tools/camera.hpp"

namespace kdpack::render {

struct PointLight {
    Point3 position;
    float intensity = 1.0f; ///< for the path tracer (the AO shading ignores it)
};

/// The light for `view` of a scene with `bounds`; `probe` traces the scene (two rays, for an
/// inside view).
PointLight point_light_for(const tools::View& view, const Box3& bounds, const TraceBackend& probe);

/// A light at `position` as bright as point_light_for() makes it for an outside view: the
/// --light eye of kdpack-render.
PointLight light_at(Point3 position, const tools::View& view);

} // namespace kdpack::render
