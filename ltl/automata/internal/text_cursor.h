#pragma once
// A reading position in a text with 1-based line and column, shared by the lexers of LTL formulas
// (parser.cc) and of HOA automata (hoa.cc) so that both report positions the same way.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace ferry::ltl::internal {

class TextCursor {
 public:
  explicit TextCursor(std::string_view text) : text_(text) {}

  bool at_end() const { return position_ >= text_.size(); }
  /// The character `offset` places ahead, or '\0' past the end.
  char peek(std::size_t offset = 0) const {
    return position_ + offset < text_.size() ? text_[position_ + offset] : '\0';
  }
  bool starts_with(std::string_view prefix) const { return text_.substr(position_, prefix.size()) == prefix; }
  int line() const { return line_; }
  int column() const { return column_; }

  /// Moves `count` characters on (stopping at the end), counting lines.
  void advance(std::size_t count = 1) {
    for (std::size_t i = 0; i < count && !at_end(); ++i) {
      if (text_[position_] == '\n') {
        ++line_;
        column_ = 1;
      } else {
        ++column_;
      }
      ++position_;
    }
  }

  /// Reads characters while `accept` holds for them (never past the end).
  template <typename Predicate>
  std::string take_while(Predicate accept) {
    std::string taken;
    while (!at_end() && accept(peek())) {
      taken += peek();
      advance();
    }
    return taken;
  }

  void skip_whitespace() {
    while (!at_end() && (peek() == ' ' || peek() == '\t' || peek() == '\n' || peek() == '\r')) advance();
  }

  /// At an opening '"': reads to the closing one, a backslash taking the next character literally.
  /// Returns the content, or nothing when the text ends first.
  std::optional<std::string> read_quoted() {
    advance();  // opening quote
    std::string content;
    while (!at_end() && peek() != '"') {
      if (peek() == '\\') advance();
      if (at_end()) return std::nullopt;
      content += peek();
      advance();
    }
    if (at_end()) return std::nullopt;
    advance();  // closing quote
    return content;
  }

 private:
  std::string_view text_;
  std::size_t position_ = 0;
  int line_ = 1;
  int column_ = 1;
};

}  // namespace ferry::ltl::internal
