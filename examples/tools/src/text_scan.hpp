// A tokenizer over in-memory text for the ASCII readers (internal to kdpack::tools).
#pragma once

#include <charconv>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include "kdpack/error.hpp"

namespace kdpack::tools::detail {

/// Reads white-space separated tokens; every failure names the file and the line number.
class TextScanner {
  public:
    TextScanner(std::span<const unsigned char> text, std::string what)
        : text_(reinterpret_cast<const char*>(text.data()), text.size()), what_(std::move(what)) {}

    /// Skips blanks, newlines and '#' comments when `comments` is true.
    void skip_space(bool comments) {
        while (pos_ < text_.size()) {
            const char c = text_[pos_];
            if (c == '\n') ++line_;
            if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v') {
                ++pos_;
            } else if (comments && c == '#') {
                while (pos_ < text_.size() && text_[pos_] != '\n')
                    ++pos_;
            } else {
                break;
            }
        }
    }
    /// Whether the current line has another token (blanks and comments skipped, no newline).
    bool more_on_line(bool comments) {
        while (pos_ < text_.size() &&
               (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\r'))
            ++pos_;
        if (pos_ == text_.size() || text_[pos_] == '\n') return false;
        return !(comments && text_[pos_] == '#');
    }
    /// Skips the rest of the current line, newline included.
    void skip_line() {
        while (pos_ < text_.size() && text_[pos_] != '\n')
            ++pos_;
        if (pos_ < text_.size()) {
            ++pos_;
            ++line_;
        }
    }
    std::string_view token(bool comments, const char* expected) {
        skip_space(comments);
        const std::size_t begin = pos_;
        while (pos_ < text_.size() && !is_space(text_[pos_]) && !(comments && text_[pos_] == '#'))
            ++pos_;
        if (begin == pos_) fail(std::string("unexpected end of file, expected ") + expected);
        return text_.substr(begin, pos_ - begin);
    }
    template <class T>
    T number(bool comments, const char* expected) {
        std::string_view t = token(comments, expected);
        if (t.size() > 1 && t[0] == '+') t.remove_prefix(1); // from_chars rejects a plus sign
        T value{};
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
        if (ec != std::errc{} || end != t.data() + t.size()) {
            // Appended piecewise: GCC 12 warns falsely (-Wrestrict, PR 105651) on "'" + string.
            std::string message(1, '\'');
            message.append(t.substr(0, 32)).append("' is not a valid ").append(expected);
            fail(message);
        }
        return value;
    }
    std::size_t remaining() const { return text_.size() - pos_; }
    [[noreturn]] void fail(const std::string& message) const {
        throw Error(ErrorCode::io, what_ + ":" + std::to_string(line_) + ": " + message);
    }

  private:
    static bool is_space(char c) {
        return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
    }
    std::string_view text_;
    std::string what_;
    std::size_t pos_ = 0;
    std::size_t line_ = 1;
};

} // namespace kdpack::tools::detail
