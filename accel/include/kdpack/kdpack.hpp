// kdpack's umbrella header: everything a renderer needs to build a Scene and trace single
// rays, Embree-layout 4/8/16-wide packets and ray streams. Lower layers (kd-tree, SIMD
// kernels) have their own headers; see docs/api.md.
#pragma once

#include "kdpack/box.hpp"      // Box3
#include "kdpack/error.hpp"    // kdpack::Error, ErrorCode
#include "kdpack/isa.hpp"      // Isa, selected_isa(), isa_supported()
#include "kdpack/kd_build.hpp" // KdBuildOptions, KdBuildReport
#include "kdpack/mesh.hpp"     // MeshView
#include "kdpack/packet.hpp"   // RayPacket<W>, HitPacket<W>, clear_hits(), ray_at(), set_ray()
#include "kdpack/query.hpp"    // QueryContext, TraversalStats, Coherence
#include "kdpack/ray.hpp"      // Ray, Hit, kInvalidPrim
#include "kdpack/scene.hpp"    // Scene, SceneOptions
#include "kdpack/vec.hpp"      // Point3, Vec3
