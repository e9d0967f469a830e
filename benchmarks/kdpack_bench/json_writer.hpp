// A minimal streaming JSON writer for the benchmark report: objects, arrays, strings, numbers
// and booleans, with commas and indentation handled here so the report code reads like the
// document it writes. Non-finite numbers are written as null (JSON has no NaN or Inf).
#pragma once

#include <cstdint>
#include <ostream>
#include <string_view>
#include <vector>

namespace kdpack::bench {

class JsonWriter {
  public:
    explicit JsonWriter(std::ostream& out) : out_(out) {}

    void begin_object();
    void end_object();
    void begin_array();
    void end_array();
    /// The key of the next member of the current object.
    void key(std::string_view name);

    void value(std::string_view text);
    void value(const char* text) { value(std::string_view(text)); }
    void value(double number);
    void value(std::int64_t number);
    void value(std::uint64_t number);
    void value(int number) { value(static_cast<std::int64_t>(number)); }
    void value(bool flag);

    /// key(name) then value(v).
    template <class T>
    void member(std::string_view name, const T& v) {
        key(name);
        value(v);
    }

  private:
    void before_value();
    void newline();
    void write_string(std::string_view text);

    std::ostream& out_;
    std::vector<bool> first_in_scope_; ///< one entry per open object/array
    bool after_key_ = false;
};

} // namespace kdpack::bench
