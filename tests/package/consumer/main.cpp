// Smallest program that uses the installed package: pick the ISA and trace one ray.
#include <cstdio>

#include <kdpack/isa.hpp>
#include <kdpack/ray.hpp>

int main() {
    const kdpack::Ray ray = kdpack::Ray::segment({0, 0, 0}, {0, 2, 0});
    const kdpack::Point3 mid = ray.at(0.5f);
    std::printf("isa=%s mid.y=%g\n", kdpack::isa_name(kdpack::selected_isa()).data(), mid.y);
    return mid.y == 1.0f ? 0 : 1;
}
