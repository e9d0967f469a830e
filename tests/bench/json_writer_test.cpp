// The JSON writer of the benchmark report: commas, nesting, escaping, non-finite numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "json_writer.hpp"

namespace kdpack::bench {
namespace {

TEST(JsonWriter, WritesNestedObjectsAndArrays) {
    std::ostringstream out;
    JsonWriter json(out);
    json.begin_object();
    json.member("name", "conference");
    json.member("rays", 3);
    json.key("list");
    json.begin_array();
    json.value(1.5);
    json.value(true);
    json.begin_object();
    json.end_object();
    json.end_array();
    json.end_object();
    EXPECT_EQ(out.str(), "{\n  \"name\": \"conference\",\n  \"rays\": 3,\n  \"list\": [\n"
                         "    1.5,\n    true,\n    {}\n  ]\n}\n");
}

TEST(JsonWriter, EscapesStringsAndWritesNonFiniteAsNull) {
    std::ostringstream out;
    JsonWriter json(out);
    json.begin_array();
    json.value("a\"b\\c\nd\x01");
    json.value(std::nan(""));
    json.value(INFINITY);
    json.end_array();
    EXPECT_EQ(out.str(), "[\n  \"a\\\"b\\\\c\\nd\\u0001\",\n  null,\n  null\n]");
}

TEST(JsonWriter, LargeCountsKeepEveryDigit) {
    std::ostringstream out;
    JsonWriter json(out);
    json.value(std::uint64_t{12345678901234ull});
    EXPECT_EQ(out.str(), "12345678901234");
}

} // namespace
} // namespace kdpack::bench
