#include "ply_reader.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>

#include "allocation.hpp"
#include "content.hpp"
#include "polygon.hpp"
#include "text_scan.hpp"

namespace kdpack::tools::detail {

namespace {

enum class Encoding { ascii, binary_le, binary_be };
enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

std::optional<Type> parse_type(std::string_view name) {
    static constexpr std::array<std::pair<std::string_view, Type>, 16> kNames{{
        {"char", Type::i8},
        {"int8", Type::i8},
        {"uchar", Type::u8},
        {"uint8", Type::u8},
        {"short", Type::i16},
        {"int16", Type::i16},
        {"ushort", Type::u16},
        {"uint16", Type::u16},
        {"int", Type::i32},
        {"int32", Type::i32},
        {"uint", Type::u32},
        {"uint32", Type::u32},
        {"float", Type::f32},
        {"float32", Type::f32},
        {"double", Type::f64},
        {"float64", Type::f64},
    }};
    for (const auto& [n, t] : kNames)
        if (n == name) return t;
    return std::nullopt;
}

std::size_t size_of(Type t) {
    constexpr std::array<std::size_t, 8> kSizes{1, 1, 2, 2, 4, 4, 4, 8};
    return kSizes[static_cast<int>(t)];
}

/// The longest list a count of type `t` can announce.
std::size_t max_list_length(Type t) {
    constexpr std::array<std::size_t, 6> kMax{127, 255, 32767, 65535, 2147483647, 4294967295};
    return kMax[static_cast<int>(t)]; // list counts are integer types (parse_header checks)
}

struct Property {
    std::string name;
    Type type = Type::f32;
    std::optional<Type> list_count; ///< set for "property list <count> <type> name"
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;
};

struct Header {
    Encoding encoding = Encoding::ascii;
    std::vector<Element> elements;
    std::size_t data_offset = 0; ///< first byte after "end_header\n"
};

Header parse_header(std::span<const unsigned char> bytes, const std::string& what) {
    // The header is text up to and including the "end_header" line.
    const std::string_view all(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    const std::size_t end = all.find("end_header");
    if (!all.starts_with("ply") || end == std::string_view::npos)
        throw Error(ErrorCode::io, what + ": not a PLY file");
    const std::size_t eol = all.find('\n', end);
    if (eol == std::string_view::npos) throw Error(ErrorCode::io, what + ": PLY header is cut off");

    Header header;
    header.data_offset = eol + 1;
    TextScanner scan(bytes.first(end), what);
    scan.token(false, "'ply'");
    bool have_format = false;
    while (scan.remaining() > 0) {
        scan.skip_space(false);
        if (scan.remaining() == 0) break;
        const std::string_view keyword = scan.token(false, "a header keyword");
        if (keyword == "comment" || keyword == "obj_info") {
            scan.skip_line();
        } else if (keyword == "format") {
            const std::string_view format = scan.token(false, "a PLY format");
            if (format == "ascii")
                header.encoding = Encoding::ascii;
            else if (format == "binary_little_endian")
                header.encoding = Encoding::binary_le;
            else if (format == "binary_big_endian")
                header.encoding = Encoding::binary_be;
            else
                scan.fail("unknown PLY format '" + std::string(format.substr(0, 32)) + "'");
            if (scan.token(false, "a format version") != "1.0")
                scan.fail("unsupported PLY version");
            have_format = true;
        } else if (keyword == "element") {
            Element e;
            e.name = scan.token(false, "an element name");
            e.count = scan.number<std::uint64_t>(false, "element count");
            header.elements.push_back(std::move(e));
        } else if (keyword == "property") {
            if (header.elements.empty()) scan.fail("property before any element");
            Property p;
            std::string_view type = scan.token(false, "a property type");
            if (type == "list") {
                p.list_count = parse_type(scan.token(false, "a list count type"));
                if (!p.list_count || *p.list_count == Type::f32 || *p.list_count == Type::f64)
                    scan.fail("list count type must be an integer type");
                type = scan.token(false, "a list item type");
            }
            const auto t = parse_type(type);
            if (!t) scan.fail("unknown property type '" + std::string(type.substr(0, 32)) + "'");
            p.type = *t;
            p.name = scan.token(false, "a property name");
            header.elements.back().properties.push_back(std::move(p));
        } else {
            scan.fail("unknown PLY header keyword '" + std::string(keyword.substr(0, 32)) + "'");
        }
    }
    if (!have_format) throw Error(ErrorCode::io, what + ": PLY header has no format line");
    return header;
}

/// One value in ASCII takes at least a digit and a separator; at most (for the content bound)
/// this many characters: a double with 17 digits and an exponent takes 24, with its separator.
constexpr std::size_t kMinAsciiValueBytes = 2;
constexpr std::size_t kMaxAsciiValueBytes = 64;

std::size_t min_value_bytes(Type type, Encoding encoding) {
    return encoding == Encoding::ascii ? kMinAsciiValueBytes : size_of(type);
}

/// The fewest bytes one item of `e` takes: every list empty.
std::size_t min_item_bytes(const Element& e, Encoding encoding) {
    std::size_t bytes = 0;
    for (const Property& p : e.properties)
        bytes += min_value_bytes(p.list_count.value_or(p.type), encoding);
    return bytes;
}

/// The most bytes one item of `e` can take: every list as long as its count type allows.
std::size_t max_item_bytes(const Element& e, Encoding encoding) {
    const bool ascii = encoding == Encoding::ascii;
    std::size_t bytes = 0;
    for (const Property& p : e.properties) {
        const std::size_t value = ascii ? kMaxAsciiValueBytes : size_of(p.type);
        const std::size_t list =
            p.list_count ? saturating_mul(max_list_length(*p.list_count), value) : 0;
        const std::size_t count = !p.list_count ? value
                                  : ascii       ? kMaxAsciiValueBytes
                                                : size_of(*p.list_count);
        bytes = saturating_add(bytes, saturating_add(count, list));
    }
    return bytes;
}

/// Reads values one by one from the data section, in the file's encoding.
class ValueReader {
  public:
    ValueReader(std::span<const unsigned char> data, Encoding encoding, const std::string& what)
        : data_(data), encoding_(encoding), what_(what), text_(data, what + " (data)") {}

    double read(Type type) {
        if (encoding_ == Encoding::ascii) {
            // float properties are parsed as float directly: going through double could round
            // twice and differ from the file's value in the last bit.
            if (type == Type::f32) return text_.number<float>(false, "number");
            if (type == Type::f64) return text_.number<double>(false, "number");
            return static_cast<double>(text_.number<std::int64_t>(false, "integer"));
        }
        const std::size_t n = size_of(type);
        if (data_.size() - pos_ < n)
            throw Error(ErrorCode::io, what_ + ": binary PLY data ends early (truncated file)");
        unsigned char raw[8];
        std::memcpy(raw, data_.data() + pos_, n);
        pos_ += n;
        if ((encoding_ == Encoding::binary_be) != (std::endian::native == std::endian::big))
            std::reverse(raw, raw + n);
        return decode(type, raw);
    }
    /// How many more items of at least `item_bytes` bytes (binary) or characters (ascii) the
    /// data can hold: bounds every declared count before anything is allocated for it. The
    /// last ASCII item of a file may lack its separator.
    std::size_t fits(std::size_t item_bytes) const {
        const std::size_t left =
            encoding_ == Encoding::ascii ? text_.remaining() + 1 : data_.size() - pos_;
        return left / std::max<std::size_t>(item_bytes, 1);
    }

  private:
    static double decode(Type type, const unsigned char* raw) {
        auto as = [raw]<class T>(T) {
            T v;
            std::memcpy(&v, raw, sizeof v);
            return static_cast<double>(v);
        };
        switch (type) {
        case Type::i8:
            return as(std::int8_t{});
        case Type::u8:
            return as(std::uint8_t{});
        case Type::i16:
            return as(std::int16_t{});
        case Type::u16:
            return as(std::uint16_t{});
        case Type::i32:
            return as(std::int32_t{});
        case Type::u32:
            return as(std::uint32_t{});
        case Type::f32:
            return as(float{});
        case Type::f64:
            return as(double{});
        }
        return 0.0;
    }

    std::span<const unsigned char> data_;
    Encoding encoding_;
    const std::string& what_;
    TextScanner text_;
    std::size_t pos_ = 0;
};

/// An integer-valued index read as double; PLY indices are 32-bit at most, so it is exact.
std::int64_t as_index(double v, const std::string& what) {
    if (!(v >= -2147483648.0 && v <= 4294967295.0) ||
        v != static_cast<double>(static_cast<std::int64_t>(v)))
        throw Error(ErrorCode::io, what + ": vertex index is not an integer");
    return static_cast<std::int64_t>(v);
}

} // namespace

Mesh read_ply(std::span<const unsigned char> bytes, const std::string& what) {
    const Header header = parse_header(bytes, what);
    ValueReader in(bytes.subspan(header.data_offset), header.encoding, what);

    Mesh mesh;
    std::size_t vertex_count = 0;
    bool have_faces = false;
    std::vector<std::int64_t> corners;
    for (const Element& e : header.elements) {
        // A count beyond what the rest of the data can hold at the item's smallest size is a
        // lie; checking first also keeps it from sizing an allocation.
        const std::size_t min_item = min_item_bytes(e, header.encoding);
        if (e.count > in.fits(min_item))
            throw Error(ErrorCode::io, what + ": element '" + e.name + "' declares " +
                                           std::to_string(e.count) + " items of at least " +
                                           std::to_string(min_item) +
                                           " bytes, more than the file holds");
        const bool is_vertex = e.name == "vertex";
        const bool is_face = e.name == "face";
        std::array<int, 3> xyz{-1, -1, -1};
        int list = -1;
        for (std::size_t p = 0; p < e.properties.size(); ++p) {
            const Property& prop = e.properties[p];
            if (is_vertex && !prop.list_count && prop.name.size() == 1 && prop.name[0] >= 'x' &&
                prop.name[0] <= 'z')
                xyz[prop.name[0] - 'x'] = static_cast<int>(p);
            if (is_face && prop.list_count &&
                (prop.name == "vertex_indices" || prop.name == "vertex_index"))
                list = static_cast<int>(p);
        }
        if (is_vertex) {
            if (std::count(xyz.begin(), xyz.end(), -1) > 0)
                throw Error(ErrorCode::io, what + ": element 'vertex' lacks an x, y or z property");
            if (e.count > std::numeric_limits<std::uint32_t>::max())
                throw Error(ErrorCode::io, what + ": more than 2^32 vertices");
            vertex_count = e.count;
            checked_size(mesh.positions, 3 * vertex_count, what);
        }
        if (is_face) {
            if (list < 0)
                throw Error(ErrorCode::io, what + ": element 'face' has no vertex_indices list");
            have_faces = true;
            // Room for the triangles the data can hold, not for every face the header claims.
            const std::size_t triangle =
                min_item + 3 * min_value_bytes(e.properties[list].type, header.encoding);
            checked_size(mesh.indices, 3 * std::min(e.count, in.fits(triangle)), what, true);
        }
        for (std::uint64_t item = 0; item < e.count; ++item) {
            for (std::size_t p = 0; p < e.properties.size(); ++p) {
                const Property& prop = e.properties[p];
                if (prop.list_count) {
                    const double n = in.read(*prop.list_count);
                    const auto fit = in.fits(min_value_bytes(prop.type, header.encoding));
                    if (!(n >= 0.0) || n > static_cast<double>(fit))
                        throw Error(ErrorCode::io, what + ": list length out of range");
                    checked_size(corners, static_cast<std::size_t>(n), what);
                    for (auto& c : corners)
                        c = as_index(in.read(prop.type), what);
                    if (static_cast<int>(p) == list)
                        append_fan<std::int64_t>(mesh.indices, corners, vertex_count, what);
                    continue;
                }
                const double value = in.read(prop.type);
                for (int axis = 0; axis < 3; ++axis)
                    if (is_vertex && xyz[axis] == static_cast<int>(p))
                        mesh.positions[3 * item + axis] = static_cast<float>(value);
            }
        }
    }
    if (vertex_count == 0 && !have_faces)
        throw Error(ErrorCode::io, what + ": PLY file has no vertex or face element");
    return mesh;
}

std::size_t ply_content_bound(std::span<const unsigned char> head, const std::string& what) {
    const Header header = parse_header(head, what);
    std::size_t bytes = header.data_offset;
    for (const Element& e : header.elements)
        bytes = saturating_add(bytes, saturating_mul(e.count, max_item_bytes(e, header.encoding)));
    return bytes;
}

} // namespace kdpack::tools::detail
