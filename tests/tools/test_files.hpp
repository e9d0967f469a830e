// Writers for small mesh files in every format load_mesh() reads, used by the loader tests.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace kdpack::tools::test {

/// A unit cube as 8 vertices and 6 quads (counter-clockwise seen from outside).
inline const std::vector<float> kCubePositions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,
                                                  0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
inline const std::vector<std::vector<std::uint32_t>> kCubeQuads = {
    {0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};

/// The cube's quads fan-split as (0, i, i+1): what the loaders must produce, in this order.
inline std::vector<std::uint32_t> cube_triangles() {
    std::vector<std::uint32_t> t;
    for (const auto& q : kCubeQuads)
        t.insert(t.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
    return t;
}

using Bytes = std::vector<unsigned char>;

inline Bytes bytes_of(const std::string& s) {
    return Bytes(s.begin(), s.end());
}

inline std::string text(const Bytes& b) {
    return std::string(b.begin(), b.end());
}

inline void write_bytes(const std::filesystem::path& path, const Bytes& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
}

/// gzip-compresses in memory (windowBits 15 + 16 selects the gzip wrapper).
inline Bytes gzip_bytes(const Bytes& raw) {
    z_stream zs{};
    deflateInit2(&zs, 9, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
    Bytes out(deflateBound(&zs, raw.size()) + 32);
    zs.next_in = const_cast<Bytef*>(raw.data());
    zs.avail_in = static_cast<uInt>(raw.size());
    zs.next_out = out.data();
    zs.avail_out = static_cast<uInt>(out.size());
    deflate(&zs, Z_FINISH);
    out.resize(zs.total_out);
    deflateEnd(&zs);
    return out;
}

/// gzip of `prefix` followed by `count` copies of `unit`, built in time and memory of one
/// copy: the unit is deflated once after a full flush (which makes its blocks independent of
/// what precedes them) and its compressed bytes are repeated; the CRC-32 is combined. A
/// gigabyte of zeros (1 MiB units) is a 1 MB file made in milliseconds: a gzip bomb.
inline Bytes gzip_repeated(const Bytes& prefix, const Bytes& unit, std::size_t count) {
    z_stream zs{};
    deflateInit2(&zs, 9, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY); // raw deflate: own wrapper
    auto deflate_part = [&zs](const Bytes& in, int flush) {
        Bytes out(deflateBound(&zs, in.size()) + 64);
        zs.next_in = const_cast<Bytef*>(in.data());
        zs.avail_in = static_cast<uInt>(in.size());
        zs.next_out = out.data();
        zs.avail_out = static_cast<uInt>(out.size());
        deflate(&zs, flush);
        out.resize(out.size() - zs.avail_out);
        return out;
    };
    Bytes gz = {0x1f, 0x8b, 8, 0, 0, 0, 0, 0, 0, 3}; // deflate, no name, no time, Unix
    const Bytes head = deflate_part(prefix, Z_FULL_FLUSH);
    const Bytes body = deflate_part(unit, Z_FULL_FLUSH);
    const Bytes tail = deflate_part({}, Z_FINISH);
    deflateEnd(&zs);
    gz.insert(gz.end(), head.begin(), head.end());
    uLong crc = crc32(0, prefix.data(), static_cast<uInt>(prefix.size()));
    const uLong unit_crc = crc32(0, unit.data(), static_cast<uInt>(unit.size()));
    for (std::size_t i = 0; i < count; ++i) {
        gz.insert(gz.end(), body.begin(), body.end());
        crc = crc32_combine(crc, unit_crc, static_cast<z_off_t>(unit.size()));
    }
    gz.insert(gz.end(), tail.begin(), tail.end());
    const auto size = static_cast<std::uint32_t>(prefix.size() + count * unit.size());
    for (const std::uint32_t word : {static_cast<std::uint32_t>(crc), size})
        for (int byte = 0; byte < 4; ++byte)
            gz.push_back(static_cast<unsigned char>(word >> 8 * byte));
    return gz;
}

/// A scratch folder in memory when the system has one (the tests write a few thousand small
/// files; on a busy disk that alone took tens of seconds), else the temp folder.
inline std::filesystem::path scratch_root() {
    std::error_code ec;
    if (std::filesystem::is_directory("/dev/shm", ec)) return "/dev/shm";
    return std::filesystem::temp_directory_path();
}

inline Bytes cube_obj() {
    std::string s = "# cube\no cube\n";
    for (std::size_t v = 0; v < 8; ++v)
        s += "v " + std::to_string(kCubePositions[3 * v]) + " " +
             std::to_string(kCubePositions[3 * v + 1]) + " " +
             std::to_string(kCubePositions[3 * v + 2]) + "\n";
    for (const auto& q : kCubeQuads)
        s += "f " + std::to_string(q[0] + 1) + " " + std::to_string(q[1] + 1) + " " +
             std::to_string(q[2] + 1) + " " + std::to_string(q[3] + 1) + "\n";
    return bytes_of(s);
}

inline std::string ply_header(const char* format) {
    return std::string("ply\nformat ") + format +
           " 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
           "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
}

inline Bytes cube_ply_ascii() {
    std::string s = ply_header("ascii");
    for (std::size_t v = 0; v < 8; ++v)
        s += std::to_string(kCubePositions[3 * v]) + " " +
             std::to_string(kCubePositions[3 * v + 1]) + " " +
             std::to_string(kCubePositions[3 * v + 2]) + "\n";
    for (const auto& q : kCubeQuads)
        s += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
             " " + std::to_string(q[3]) + "\n";
    return bytes_of(s);
}

template <class T>
void append_raw(Bytes& b, const T& value) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    b.insert(b.end(), raw, raw + sizeof(T));
}

inline Bytes cube_ply_binary() {
    Bytes b = bytes_of(ply_header("binary_little_endian"));
    for (const float p : kCubePositions)
        append_raw(b, p);
    for (const auto& q : kCubeQuads) {
        b.push_back(4);
        for (const std::uint32_t i : q)
            append_raw(b, static_cast<std::int32_t>(i));
    }
    return b;
}

inline Bytes cube_off() {
    std::string s = "OFF\n# a cube\n8 6 12\n";
    for (std::size_t v = 0; v < 8; ++v)
        s += std::to_string(kCubePositions[3 * v]) + " " +
             std::to_string(kCubePositions[3 * v + 1]) + " " +
             std::to_string(kCubePositions[3 * v + 2]) + "\n";
    for (const auto& q : kCubeQuads)
        s += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
             " " + std::to_string(q[3]) + "\n";
    return bytes_of(s);
}

/// The binary buffer of the glTF cube: 8 float3 positions, then 36 uint32 indices.
inline Bytes gltf_buffer() {
    Bytes b;
    for (const float p : kCubePositions)
        append_raw(b, p);
    for (const std::uint32_t i : cube_triangles())
        append_raw(b, i);
    return b;
}

inline std::string base64(const Bytes& data) {
    static constexpr char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < data.size(); i += 3) {
        const std::uint32_t n = std::uint32_t{data[i]} << 16 |
                                (i + 1 < data.size() ? std::uint32_t{data[i + 1]} << 8 : 0) |
                                (i + 2 < data.size() ? std::uint32_t{data[i + 2]} : 0);
        out += kAlphabet[n >> 18 & 63];
        out += kAlphabet[n >> 12 & 63];
        out += i + 1 < data.size() ? kAlphabet[n >> 6 & 63] : '=';
        out += i + 2 < data.size() ? kAlphabet[n & 63] : '=';
    }
    return out;
}

/// glTF JSON for the cube drawn by two nodes: the identity one and one translated by +10 in x,
/// so the loader must apply node transforms and instance the mesh twice. `buffer_uri` is empty
/// for GLB (buffer 0 is the BIN chunk).
inline std::string gltf_json(const std::string& buffer_uri) {
    const std::size_t bytes = gltf_buffer().size();
    std::string uri = buffer_uri.empty() ? "" : "\"uri\":\"" + buffer_uri + "\",";
    return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1]}],)"
           R"("nodes":[{"mesh":0},{"mesh":0,"translation":[10,0,0]}],)"
           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"mode":4}]}],)"
           R"("accessors":[{"bufferView":0,"componentType":5126,"count":8,"type":"VEC3",)"
           R"("min":[0,0,0],"max":[1,1,1]},)"
           R"({"bufferView":1,"componentType":5125,"count":36,"type":"SCALAR"}],)"
           R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":96},)"
           R"({"buffer":0,"byteOffset":96,"byteLength":144}],)"
           R"("buffers":[{)" +
           uri + "\"byteLength\":" + std::to_string(bytes) + "}]}";
}

inline Bytes cube_gltf() {
    return bytes_of(gltf_json("data:application/octet-stream;base64," + base64(gltf_buffer())));
}

inline Bytes cube_glb() {
    std::string json = gltf_json("");
    while (json.size() % 4 != 0)
        json += ' ';
    Bytes bin = gltf_buffer();
    while (bin.size() % 4 != 0)
        bin.push_back(0);
    Bytes b = bytes_of("glTF");
    append_raw(b, std::uint32_t{2});
    append_raw(b, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
    append_raw(b, static_cast<std::uint32_t>(json.size()));
    b.insert(b.end(), {'J', 'S', 'O', 'N'});
    b.insert(b.end(), json.begin(), json.end());
    append_raw(b, static_cast<std::uint32_t>(bin.size()));
    b.insert(b.end(), {'B', 'I', 'N', '\0'});
    b.insert(b.end(), bin.begin(), bin.end());
    return b;
}

} // namespace kdpack::tools::test
