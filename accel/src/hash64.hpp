// A 64-bit hash for saved trees: XXH64 (Y. Collet, xxHash, "XXH64 algorithm description",
// github.com/Cyan4973/xxHash/blob/dev/doc/xxhash_spec.md), written here from that description
// because the core library depends only on xsimd and TBB. It reads 32 bytes per step in four
// independent lanes, so hashing is far cheaper than reading the file it checks, and its
// digests equal the reference implementation's (tests/accel/kd_tree_io_test.cpp checks known
// values), so a saved file can be checked with any XXH64 tool. Not a cryptographic hash: it
// detects corruption and stale files, not deliberate forgery.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace kdpack::detail {

/// XXH64 over bytes given in any number of pieces: update() the pieces in order, then
/// digest() (which may be called at any time and does not change the state). Words are read
/// in the machine's byte order; the digests are the reference's on a little-endian machine.
class Hash64 {
  public:
    explicit Hash64(std::uint64_t seed = 0)
        : seed_(seed), lanes_{seed + kP1 + kP2, seed + kP2, seed, seed - kP1} {}

    void update(const void* data, std::size_t size) {
        if (size == 0) return; // data may be null (an empty vector's)
        const auto* p = static_cast<const unsigned char*>(data);
        total_ += size;
        if (buffered_ > 0) {
            const std::size_t take = size < kStripe - buffered_ ? size : kStripe - buffered_;
            std::memcpy(buffer_ + buffered_, p, take);
            buffered_ += take;
            p += take;
            size -= take;
            if (buffered_ < kStripe) return;
            stripe(buffer_);
            buffered_ = 0;
        }
        for (; size >= kStripe; p += kStripe, size -= kStripe)
            stripe(p);
        std::memcpy(buffer_, p, size);
        buffered_ = size;
    }

    std::uint64_t digest() const {
        std::uint64_t h;
        if (total_ >= kStripe) {
            h = std::rotl(lanes_[0], 1) + std::rotl(lanes_[1], 7) + std::rotl(lanes_[2], 12) +
                std::rotl(lanes_[3], 18);
            for (const std::uint64_t lane : lanes_)
                h = (h ^ round(0, lane)) * kP1 + kP4;
        } else {
            h = seed_ + kP5;
        }
        h += total_;
        const unsigned char* p = buffer_;
        std::size_t left = buffered_;
        for (; left >= 8; p += 8, left -= 8)
            h = std::rotl(h ^ round(0, load<std::uint64_t>(p)), 27) * kP1 + kP4;
        if (left >= 4) {
            h = std::rotl(h ^ (std::uint64_t{load<std::uint32_t>(p)} * kP1), 23) * kP2 + kP3;
            p += 4;
            left -= 4;
        }
        for (; left > 0; ++p, --left)
            h = std::rotl(h ^ (std::uint64_t{*p} * kP5), 11) * kP1;
        h ^= h >> 33;
        h *= kP2;
        h ^= h >> 29;
        h *= kP3;
        h ^= h >> 32;
        return h;
    }

    /// XXH64 of one buffer.
    static std::uint64_t of(const void* data, std::size_t size, std::uint64_t seed = 0) {
        Hash64 hash(seed);
        hash.update(data, size);
        return hash.digest();
    }

  private:
    static constexpr std::uint64_t kP1 = 0x9E3779B185EBCA87u, kP2 = 0xC2B2AE3D27D4EB4Fu,
                                   kP3 = 0x165667B19E3779F9u, kP4 = 0x85EBCA77C2B2AE63u,
                                   kP5 = 0x27D4EB2F165667C5u;
    static constexpr std::size_t kStripe = 32;

    template <class T>
    static T load(const unsigned char* p) {
        T value;
        std::memcpy(&value, p, sizeof value);
        return value;
    }
    static std::uint64_t round(std::uint64_t acc, std::uint64_t lane) {
        return std::rotl(acc + lane * kP2, 31) * kP1;
    }
    void stripe(const unsigned char* p) {
        for (std::size_t i = 0; i < 4; ++i)
            lanes_[i] = round(lanes_[i], load<std::uint64_t>(p + 8 * i));
    }

    std::uint64_t seed_;
    std::uint64_t lanes_[4];
    std::uint64_t total_ = 0;
    unsigned char buffer_[kStripe] = {};
    std::size_t buffered_ = 0;
};

} // namespace kdpack::detail
