// Recursive-descent parser for LTL in Spot and Spin syntax (see formula.h for the grammar).
// The first error ends parsing; it is reported with its line and column, never thrown.
#include <optional>
#include <stdexcept>

#include "common/echoed.h"
#include "common/errors.h"
#include "ltl/automata/formula.h"
#include "ltl/automata/internal/text_cursor.h"

namespace ferry::ltl {
namespace {

enum class Token {
  kEnd,
  kAtom,
  kTrue,
  kFalse,
  kLeftParen,
  kRightParen,
  kNot,
  kNext,
  kFinally,
  kGlobally,
  kAnd,
  kOr,
  kXor,
  kImplies,
  kEquiv,
  kUntil,
  kRelease,
  kWeakUntil,
  kStrongRelease,
};

struct Lexeme {
  Token token = Token::kEnd;
  std::string text;  ///< proposition name, or the operator as written (for messages)
  int line = 1;
  int column = 1;
};

/// Thrown inside the parser only, caught by parse_formula and turned into a Diagnostic.
struct SyntaxError {
  Diagnostic diagnostic;
};

bool is_identifier_start(char c) { return (c >= 'a' && c <= 'z') || c == '_'; }
bool is_identifier_char(char c) {
  return is_identifier_start(c) || (c >= '0' && c <= '9') || c == '@' || c == '.';
}

class Lexer {
 public:
  explicit Lexer(std::string_view text) : cursor_(text) {}

  Lexeme next() {
    cursor_.skip_whitespace();
    Lexeme lexeme;
    lexeme.line = cursor_.line();
    lexeme.column = cursor_.column();
    if (cursor_.at_end()) return lexeme;
    const char c = cursor_.peek();
    // Multi-character operators first, longest match wins.
    struct Spelling {
      const char* text;
      Token token;
    };
    static const Spelling kSpellings[] = {
        {"<->", Token::kEquiv}, {"<=>", Token::kEquiv}, {"->", Token::kImplies},
        {"=>", Token::kImplies}, {"&&", Token::kAnd},   {"||", Token::kOr},
        {"/\\", Token::kAnd},   {"\\/", Token::kOr},    {"[]", Token::kGlobally},
        {"<>", Token::kFinally}, {"&", Token::kAnd},    {"|", Token::kOr},
        {"^", Token::kXor},     {"!", Token::kNot},     {"~", Token::kNot},
        {"(", Token::kLeftParen}, {")", Token::kRightParen},
    };
    for (const Spelling& spelling : kSpellings) {
      const std::string_view s(spelling.text);
      if (cursor_.starts_with(s)) {
        cursor_.advance(s.size());
        lexeme.token = spelling.token;
        lexeme.text = std::string(s);
        return lexeme;
      }
    }
    if (c == '"') return quoted(lexeme);
    if (c == '0' || c == '1') {
      // A lone digit is a constant; digits followed by more identifier characters are not.
      if (is_identifier_char(cursor_.peek(1)))
        throw error(lexeme, "a proposition must start with a lowercase letter or '_'");
      cursor_.advance();
      lexeme.token = c == '1' ? Token::kTrue : Token::kFalse;
      lexeme.text = std::string(1, c);
      return lexeme;
    }
    if (is_identifier_start(c)) {
      lexeme.text = cursor_.take_while(is_identifier_char);
      if (lexeme.text == "true") {
        lexeme.token = Token::kTrue;
      } else if (lexeme.text == "false") {
        lexeme.token = Token::kFalse;
      } else if (lexeme.text == "xor") {
        lexeme.token = Token::kXor;
      } else {
        lexeme.token = Token::kAtom;
      }
      return lexeme;
    }
    // One uppercase letter is one temporal operator, so Spot's "GFa" reads as G F a.
    static const Spelling kLetters[] = {
        {"X", Token::kNext},    {"F", Token::kFinally},  {"G", Token::kGlobally},
        {"U", Token::kUntil},   {"R", Token::kRelease},  {"V", Token::kRelease},
        {"W", Token::kWeakUntil}, {"M", Token::kStrongRelease},
    };
    for (const Spelling& letter : kLetters) {
      if (c == letter.text[0]) {
        cursor_.advance();
        lexeme.token = letter.token;
        lexeme.text = letter.text;
        return lexeme;
      }
    }
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f)
      throw error(lexeme, "unexpected byte " + std::to_string(static_cast<unsigned char>(c)));
    throw error(lexeme, std::string("unexpected character '") + c + "'");
  }

  static SyntaxError error(const Lexeme& at, std::string message) {
    return SyntaxError{Diagnostic{at.line, at.column, std::move(message)}};
  }

 private:
  Lexeme quoted(Lexeme lexeme) {
    std::optional<std::string> name = cursor_.read_quoted();
    if (!name) throw error(lexeme, "unterminated double-quoted proposition");
    if (name->empty()) throw error(lexeme, "empty proposition name \"\"");
    lexeme.token = Token::kAtom;
    lexeme.text = std::move(*name);
    return lexeme;
  }

  internal::TextCursor cursor_;
};

// Binding strength of binary operators (higher binds tighter); 0 means "not binary".
int binary_precedence(Token token) {
  switch (token) {
    case Token::kImplies:
    case Token::kEquiv: return 1;
    case Token::kOr: return 2;
    case Token::kXor: return 3;
    case Token::kAnd: return 4;
    case Token::kUntil:
    case Token::kRelease:
    case Token::kWeakUntil:
    case Token::kStrongRelease: return 5;
    default: return 0;
  }
}

bool right_associative(Token token) { return binary_precedence(token) == 1 || binary_precedence(token) == 5; }

Op binary_op(Token token) {
  switch (token) {
    case Token::kImplies: return Op::kImplies;
    case Token::kEquiv: return Op::kEquiv;
    case Token::kOr: return Op::kOr;
    case Token::kXor: return Op::kXor;
    case Token::kAnd: return Op::kAnd;
    case Token::kUntil: return Op::kUntil;
    case Token::kRelease: return Op::kRelease;
    case Token::kWeakUntil: return Op::kWeakUntil;
    default: return Op::kStrongRelease;
  }
}

class Parser {
 public:
  explicit Parser(std::string_view text) : lexer_(text) { current_ = lexer_.next(); }

  FormulaPtr parse() {
    FormulaPtr f = expression(1);
    if (current_.token != Token::kEnd) {
      const std::string what = current_.token == Token::kRightParen
                                   ? "unmatched ')'"
                                   : "unexpected '" + echoed(current_.text) + "' after a complete formula";
      throw Lexer::error(current_, what);
    }
    return f;
  }

 private:
  // Precedence climbing over the binary operators.
  FormulaPtr expression(int min_precedence) {
    const DepthGuard guard(*this, current_);
    FormulaPtr left = prefix();
    while (true) {
      const int precedence = binary_precedence(current_.token);
      if (precedence == 0 || precedence < min_precedence) return left;
      const Token op = current_.token;
      advance();
      FormulaPtr right = expression(right_associative(op) ? precedence : precedence + 1);
      left = make_binary(binary_op(op), std::move(left), std::move(right));
    }
  }

  FormulaPtr prefix() {
    const DepthGuard guard(*this, current_);
    const Lexeme start = current_;
    switch (current_.token) {
      case Token::kNot: advance(); return make_unary(Op::kNot, prefix());
      case Token::kNext: advance(); return make_unary(Op::kNext, prefix());
      case Token::kFinally: advance(); return make_unary(Op::kFinally, prefix());
      case Token::kGlobally: advance(); return make_unary(Op::kGlobally, prefix());
      case Token::kTrue: advance(); return make_true();
      case Token::kFalse: advance(); return make_false();
      case Token::kAtom: {
        FormulaPtr atom = make_atom(current_.text);
        advance();
        return atom;
      }
      case Token::kLeftParen: {
        advance();
        FormulaPtr inner = expression(1);
        if (current_.token != Token::kRightParen)
          throw Lexer::error(current_, current_.token == Token::kEnd
                                           ? "missing ')' for the '(' at " +
                                                 std::to_string(start.line) + ":" +
                                                 std::to_string(start.column)
                                           : "expected ')' but found '" + echoed(current_.text) + "'");
        advance();
        return inner;
      }
      case Token::kEnd: throw Lexer::error(current_, "expected formula");
      default:
        throw Lexer::error(current_, "expected formula but found '" + echoed(current_.text) + "'");
    }
  }

  void advance() { current_ = lexer_.next(); }

  // Bounds the recursion: every nesting level costs a few stack frames.
  struct DepthGuard {
    DepthGuard(Parser& parser, const Lexeme& at) : parser_(parser) {
      if (++parser_.depth_ > kMaxFormulaNesting)
        throw Lexer::error(at, "formula nested more than " + std::to_string(kMaxFormulaNesting) +
                                   " levels deep");
    }
    ~DepthGuard() { --parser_.depth_; }
    DepthGuard(const DepthGuard&) = delete;
    DepthGuard& operator=(const DepthGuard&) = delete;
    Parser& parser_;
  };

  Lexer lexer_;
  Lexeme current_;
  int depth_ = 0;
};

}  // namespace

ParseResult parse_formula(std::string_view text) {
  ParseResult result;
  try {
    Parser parser(text);
    result.formula = parser.parse();
  } catch (const SyntaxError& error) {
    result.diagnostics.push_back(error.diagnostic);
  }
  return result;
}

}  // namespace ferry::ltl
