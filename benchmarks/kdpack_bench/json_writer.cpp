#include "json_writer.hpp"

#include <cmath>
#include <cstdio>

namespace kdpack::bench {

void JsonWriter::newline() {
    out_ << '\n';
    for (std::size_t i = 0; i < first_in_scope_.size(); ++i)
        out_ << "  ";
}

void JsonWriter::before_value() {
    if (after_key_) {
        after_key_ = false;
        return;
    }
    if (first_in_scope_.empty()) return;
    if (!first_in_scope_.back()) out_ << ',';
    first_in_scope_.back() = false;
    newline();
}

void JsonWriter::begin_object() {
    before_value();
    out_ << '{';
    first_in_scope_.push_back(true);
}

void JsonWriter::end_object() {
    const bool empty = first_in_scope_.back();
    first_in_scope_.pop_back();
    if (!empty) newline();
    out_ << '}';
    if (first_in_scope_.empty()) out_ << '\n';
}

void JsonWriter::begin_array() {
    before_value();
    out_ << '[';
    first_in_scope_.push_back(true);
}

void JsonWriter::end_array() {
    const bool empty = first_in_scope_.back();
    first_in_scope_.pop_back();
    if (!empty) newline();
    out_ << ']';
}

void JsonWriter::key(std::string_view name) {
    before_value();
    write_string(name);
    out_ << ": ";
    after_key_ = true;
}

void JsonWriter::value(std::string_view text) {
    before_value();
    write_string(text);
}

void JsonWriter::value(double number) {
    before_value();
    if (!std::isfinite(number)) {
        out_ << "null";
        return;
    }
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", number);
    out_ << buffer;
}

void JsonWriter::value(std::int64_t number) {
    before_value();
    out_ << number;
}

void JsonWriter::value(std::uint64_t number) {
    before_value();
    out_ << number;
}

void JsonWriter::value(bool flag) {
    before_value();
    out_ << (flag ? "true" : "false");
}

void JsonWriter::write_string(std::string_view text) {
    out_ << '"';
    for (const char c : text) {
        switch (c) {
        case '"':
            out_ << "\\\"";
            break;
        case '\\':
            out_ << "\\\\";
            break;
        case '\n':
            out_ << "\\n";
            break;
        case '\t':
            out_ << "\\t";
            break;
        default:
            if (static_cast<unsigned char>(c) < 0x20) {
                char escaped[8];
                std::snprintf(escaped, sizeof escaped, "\\u%04x", c);
                out_ << escaped;
            } else {
                out_ << c;
            }
        }
    }
    out_ << '"';
}

} // namespace kdpack::bench
