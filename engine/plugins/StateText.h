// The text of a checkpoint: numbers written so that they read back exactly, and the reader that
// the checkpoint and the plug-ins (planners, deadlock rules) parse their state with.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

namespace coopdyna {

// A checkpoint that cannot be read: the message starts with "SOURCE:LINE:COLUMN: ".
class CheckpointError : public std::runtime_error {
public:
    CheckpointError(const std::string& source, int line, int column, const std::string& what);
};

// Appends ' ' and the shortest text of `v` that reads back as the same float.
inline void appendFloat(std::string& out, float v) {
    char buf[32];
    const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
    out += ' ';
    out.append(buf, end);
}

// Reads a checkpoint line by line, token by token, remembering where each token stands; every
// failure names the line and column.
class StateReader {
public:
    StateReader(std::string_view text, const std::string& source) : text_(text), source_(source) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw CheckpointError(source_, line_, column_, what);
    }

    // Moves to the next line, which must start with `keyword`.
    void line(std::string_view keyword) {
        if (pos_ > text_.size()) {
            column_ = 1;
            fail("ends early: expected '" + std::string(keyword) + "'");
        }
        const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
        current_ = text_.substr(pos_, end - pos_);
        pos_ = end + 1;
        ++line_;
        at_ = 0;
        const std::string_view k = token("'" + std::string(keyword) + "'");
        if (k != keyword)
            fail("expected '" + std::string(keyword) + "', found '" + std::string(k) + "'");
    }

    // Whether the next line starts with the word `keyword` (an optional line), without moving on.
    bool nextLineIs(std::string_view keyword) const {
        if (pos_ >= text_.size()) return false;
        const std::string_view next = text_.substr(pos_);
        return next.substr(0, keyword.size()) == keyword &&
               (next.size() == keyword.size() || next[keyword.size()] == ' ' ||
                next[keyword.size()] == '\n');
    }

    std::string_view token(const std::string& what) {
        while (at_ < current_.size() && current_[at_] == ' ')
            ++at_;
        column_ = static_cast<int>(at_) + 1;
        if (at_ >= current_.size()) fail("missing " + what);
        const std::size_t start = at_;
        while (at_ < current_.size() && current_[at_] != ' ')
            ++at_;
        return current_.substr(start, at_ - start);
    }

    void expect(std::string_view word) {
        const std::string_view t = token("'" + std::string(word) + "'");
        if (t != word) fail("expected '" + std::string(word) + "', found '" + std::string(t) + "'");
    }

    long integer(const std::string& what, long min, long max) {
        const std::string_view t = token(what);
        long v = 0;
        const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || p != t.data() + t.size())
            fail(what + ": '" + std::string(t) + "' is not a whole number");
        if (v < min || v > max)
            fail(what + ": " + std::to_string(v) + " is outside " + std::to_string(min) + ".." +
                 std::to_string(max));
        return v;
    }

    float number(const std::string& what) { return parse<float>(what); }
    double real(const std::string& what) { return parse<double>(what); }

    template <typename T> T parse(const std::string& what) {
        const std::string_view t = token(what);
        T v = 0;
        const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || p != t.data() + t.size() || !std::isfinite(v))
            fail(what + ": '" + std::string(t) + "' is not a finite number");
        return v;
    }

    // The rest of the line, as it is.
    std::string rest() {
        while (at_ < current_.size() && current_[at_] == ' ')
            ++at_;
        column_ = static_cast<int>(at_) + 1;
        const std::string out(current_.substr(at_));
        at_ = current_.size();
        return out;
    }

    // Nothing but white space may follow the last line.
    void endOfText() {
        for (std::size_t i = pos_; i < text_.size(); ++i)
            if (text_[i] != '\n' && text_[i] != ' ' && text_[i] != '\r') {
                ++line_;
                column_ = 1;
                fail("unexpected text after 'end'");
            }
    }

    void endOfLine() {
        while (at_ < current_.size() && current_[at_] == ' ')
            ++at_;
        column_ = static_cast<int>(at_) + 1;
        if (at_ != current_.size()) fail("unexpected '" + std::string(current_.substr(at_)) + "'");
    }

private:
    std::string_view text_;
    const std::string& source_;
    std::size_t pos_ = 0;
    std::string_view current_;
    std::size_t at_ = 0;
    int line_ = 0;
    int column_ = 1;
};

} // namespace coopdyna
