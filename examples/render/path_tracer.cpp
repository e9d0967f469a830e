#include "path_tracer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "kdpack_tools/workloads.hpp"

namespace kdpack::render {

float albedo_of(std::uint32_t geom_id) {
    static constexpr std::array<float, 6> kPalette = {0.75f, 0.5f, 0.65f, 0.35f, 0.8f, 0.55f};
    return kPalette[geom_id % kPalette.size()];
}

std::uint64_t PathTracer::trace(std::span<const PrimaryHit> hits, int sample, std::span<Rgb> sums) {
    vertices_.clear();
    for (const PrimaryHit& h : hits)
        vertices_.push_back(
            {h.local, 1.0f, h.ray, h.hit, tools::Rng(pixel_seed(h.pixel, sample, 2))});
    std::uint64_t rays = 0;
    for (int depth = 0; depth <= settings_.bounces && !vertices_.empty(); ++depth)
        rays += step(depth, sums);
    return rays;
}

std::uint64_t PathTracer::step(int depth, std::span<Rgb> sums) {
    const bool last = depth == settings_.bounces;
    shadow_rays_.clear();
    shadow_radiance_.clear();
    shadow_pixel_.clear();
    bounce_rays_.clear();
    next_.clear();
    const float inv_pi = std::numbers::inv_pi_v<float>;
    for (Vertex& v : vertices_) {
        const Vec3 n = facing_normal(v.ray, v.hit);
        // Offset along the normal instead of a tmin > 0: Embree asserts tnear >= 0 anyway, and
        // the offset also clears the triangle's own plane for grazing directions.
        const Point3 origin = v.ray.at(v.hit.t) + settings_.ray_offset * n;
        const float albedo = albedo_of(v.hit.geom);
        const Vec3 to_light = settings_.light - origin;
        const float distance2 = length_squared(to_light);
        const float cos_light = distance2 > 0.0f ? dot(n, to_light) / std::sqrt(distance2) : 0.0f;
        if (cos_light > 0.0f) {
            // Lambert: albedo / pi times the light's irradiance I cos / r^2.
            const float radiance =
                v.throughput * albedo * inv_pi * settings_.light_intensity * cos_light / distance2;
            shadow_rays_.push_back(Ray::segment(origin, settings_.light));
            shadow_radiance_.push_back(depth == 0 ? radiance
                                                  : std::min(radiance, settings_.max_indirect));
            shadow_pixel_.push_back(v.local);
        }
        if (last) continue;
        // Cosine-weighted directions: the BRDF's cosine over the pdf leaves the albedo alone.
        const float u1 = v.rng.uniform(), u2 = v.rng.uniform();
        bounce_rays_.push_back(Ray::half_line(origin, tools::cosine_direction(n, u1, u2)));
        next_.push_back({v.local, v.throughput * albedo, bounce_rays_.back(), Hit{}, v.rng});
    }

    occluded_.resize(shadow_rays_.size());
    if (!shadow_rays_.empty()) backend_.occluded(shadow_rays_, occluded_);
    for (std::size_t i = 0; i < shadow_rays_.size(); ++i) {
        if (occluded_[i] != 0) continue;
        Rgb& sum = sums[shadow_pixel_[i]];
        const float l = shadow_radiance_[i];
        sum = {sum.r + l, sum.g + l, sum.b + l};
    }

    bounce_hits_.resize(bounce_rays_.size());
    if (!bounce_rays_.empty()) backend_.intersect(bounce_rays_, bounce_hits_);
    vertices_.clear();
    for (std::size_t i = 0; i < next_.size(); ++i) {
        Vertex& v = next_[i];
        if (!bounce_hits_[i].valid()) {
            Rgb& sum = sums[v.local];
            const float l = v.throughput * settings_.sky_radiance;
            sum = {sum.r + l, sum.g + l, sum.b + l};
            continue;
        }
        v.hit = bounce_hits_[i];
        vertices_.push_back(v);
    }
    return shadow_rays_.size() + bounce_rays_.size();
}

} // namespace kdpack::render
