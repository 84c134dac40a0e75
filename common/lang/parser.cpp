#include "common/lang/parser.h"

#include "common/lang/signature.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace teleprog::lang {

namespace {

// ---------------------------------------------------------------------------------------------
// Lexer

enum class Tok : std::uint8_t {
  kIdent, kNumber, kLParen, kRParen, kLAngle, kRAngle, kComma, kSemi, kColon, kStar, kMinus,
  kLBrace, kRBrace, kComment, kBad, kEnd,
};

struct Token {
  Tok kind = Tok::kEnd;
  std::string text;      // identifier, number lexeme or comment body (after '#')
  double number = 0.0;   // kNumber: its value (finite)
  SourcePos pos;
  bool line_start = false;  // first token on its line
};

bool is_alpha(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_alnum(char c) { return is_alpha(c) || is_digit(c); }

class Lexer {
 public:
  Lexer(std::string_view text, std::vector<Diagnostic>& diags, const std::string& file)
      : s_(text), diags_(diags), file_(file) {}

  std::vector<Token> run() {
    std::vector<Token> out;
    bool line_start = true;
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == '\n') {
        advance(1);
        ++line_;
        col_ = 1;
        line_start = true;
        continue;
      }
      if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        advance(1);
        continue;
      }
      Token t;
      t.pos = {line_, col_};
      t.line_start = line_start;
      line_start = false;
      if (c == '#') {
        std::size_t j = i_ + 1;
        while (j < s_.size() && s_[j] != '\n') ++j;
        std::string body(s_.substr(i_ + 1, j - i_ - 1));
        while (!body.empty() && (body.back() == ' ' || body.back() == '\t' || body.back() == '\r'))
          body.pop_back();
        t.kind = Tok::kComment;
        t.text = std::move(body);
        advance(j - i_);
      } else if (is_digit(c) || (c == '.' && i_ + 1 < s_.size() && is_digit(s_[i_ + 1]))) {
        lex_number(t);
      } else if (is_alpha(c)) {
        std::size_t j = i_ + 1;
        while (j < s_.size() &&
               (is_alnum(s_[j]) || (s_[j] == '.' && j + 1 < s_.size() && is_alnum(s_[j + 1]))))
          ++j;
        t.kind = Tok::kIdent;
        t.text = std::string(s_.substr(i_, j - i_));
        advance(j - i_);
      } else if (punct(c, t.kind)) {
        t.text = std::string(1, c);
        advance(1);
      } else {
        lex_bad_char(t);
      }
      out.push_back(std::move(t));
    }
    Token end;
    end.kind = Tok::kEnd;
    end.pos = {line_, col_};
    end.line_start = true;
    out.push_back(end);
    return out;
  }

 private:
  static bool punct(char c, Tok& kind) {
    switch (c) {
      case '(': kind = Tok::kLParen; return true;
      case ')': kind = Tok::kRParen; return true;
      case '<': kind = Tok::kLAngle; return true;
      case '>': kind = Tok::kRAngle; return true;
      case ',': kind = Tok::kComma; return true;
      case ';': kind = Tok::kSemi; return true;
      case ':': kind = Tok::kColon; return true;
      case '*': kind = Tok::kStar; return true;
      case '-': kind = Tok::kMinus; return true;
      case '{': kind = Tok::kLBrace; return true;
      case '}': kind = Tok::kRBrace; return true;
      default: return false;
    }
  }

  // Advances n bytes; columns count UTF-8 code points (continuation bytes do not count).
  void advance(std::size_t n) {
    for (std::size_t k = 0; k < n && i_ < s_.size(); ++k, ++i_) {
      const auto b = static_cast<unsigned char>(s_[i_]);
      if ((b & 0xC0) != 0x80) ++col_;
    }
  }

  void error(SourcePos pos, std::string message) {
    diags_.push_back({file_, pos, std::move(message)});
  }

  void lex_number(Token& t) {
    std::size_t j = i_;
    while (j < s_.size() && is_digit(s_[j])) ++j;
    if (j < s_.size() && s_[j] == '.') {
      ++j;
      while (j < s_.size() && is_digit(s_[j])) ++j;
    }
    if (j < s_.size() && (s_[j] == 'e' || s_[j] == 'E')) {
      std::size_t k = j + 1;
      if (k < s_.size() && (s_[k] == '+' || s_[k] == '-')) ++k;
      if (k < s_.size() && is_digit(s_[k])) {
        while (k < s_.size() && is_digit(s_[k])) ++k;
        j = k;
      }
    }
    bool malformed = false;
    while (j < s_.size() && (is_alnum(s_[j]) || s_[j] == '.')) {
      malformed = true;
      ++j;
    }
    t.text = std::string(s_.substr(i_, j - i_));
    advance(j - i_);
    if (malformed) {
      t.kind = Tok::kBad;
      error(t.pos, "malformed number '" + t.text + "'");
      return;
    }
    double value = 0.0;
    const char* first = t.text.data();
    const char* last = first + t.text.size();
    const auto result = std::from_chars(first, last, value);
    if (result.ec != std::errc() || result.ptr != last || !std::isfinite(value)) {
      t.kind = Tok::kBad;
      error(t.pos, "number '" + t.text + "' is out of range (must be a finite double)");
      return;
    }
    t.kind = Tok::kNumber;
    t.number = value;
  }

  void lex_bad_char(Token& t) {
    const auto b = static_cast<unsigned char>(s_[i_]);
    std::size_t len = 1;
    if (b >= 0xC0 && b < 0xF8) len = b >= 0xF0 ? 4 : (b >= 0xE0 ? 3 : 2);
    bool valid_utf8 = b >= 0xC0 && b < 0xF8 && i_ + len <= s_.size();
    for (std::size_t k = 1; valid_utf8 && k < len; ++k) {
      if ((static_cast<unsigned char>(s_[i_ + k]) & 0xC0) != 0x80) valid_utf8 = false;
    }
    t.kind = Tok::kBad;
    if (valid_utf8) {
      t.text = std::string(s_.substr(i_, len));
      error(t.pos, "unexpected character '" + t.text +
                       "': the language is ASCII; write the seed's symbols (d, l, theta) as "
                       "numbers");
      advance(len);
    } else if (b >= 0x20 && b < 0x7F) {
      t.text = std::string(1, static_cast<char>(b));
      error(t.pos, "unexpected character '" + t.text + "'");
      advance(1);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(b));
      error(t.pos, std::string("unexpected byte ") + hex);
      // A stray byte counts as one column even if it looks like a UTF-8 continuation byte.
      if ((b & 0xC0) == 0x80) ++col_;
      advance(1);
    }
  }

  std::string_view s_;
  std::vector<Diagnostic>& diags_;
  const std::string& file_;
  std::size_t i_ = 0;
  int line_ = 1;
  int col_ = 1;
};

// ---------------------------------------------------------------------------------------------
// Parser

// An argument before it is matched to its slot: a bare identifier may become a symbol, a label
// or a word depending on the construct.
struct Raw {
  Arg arg;
  bool bare = false;  // a lone identifier without sign, '*' or ':'
};

class Parser {
 public:
  Parser(std::vector<Token> tokens, std::vector<Diagnostic>& diags, const std::string& file)
      : t_(std::move(tokens)), diags_(diags), file_(file) {}

  Program program() {
    Building b;
    b.prog.file = file_;
    b.implicit.implicit = true;
    while (!at(Tok::kEnd) && !stopped_) {
      const Token& tok = peek();
      if (tok.kind == Tok::kComment) {
        comment(b, tok);
        next();
      } else if (tok.kind == Tok::kIdent && tok.text == "Stream") {
        open_stream(b);
      } else if (tok.kind == Tok::kRBrace) {
        close_stream(b, tok);
        next();
      } else if (tok.kind == Tok::kIdent) {
        add_command(b);
      } else {
        if (tok.kind != Tok::kBad) {
          error(tok.pos, "expected a command such as 'Slide (<0, 0.05, 0>)', got '" + tok.text +
                             "'");
        }
        next();
        recover();
      }
    }
    return finish(std::move(b));
  }

  bool single_command(Command& c) {
    if (!at(Tok::kIdent)) {
      error(peek().pos, "expected a command such as 'Slide (<0, 0.05, 0>)'");
      return false;
    }
    if (!command(c)) return false;
    while (at(Tok::kComment)) next();
    if (!at(Tok::kEnd)) {
      error(peek().pos, "unexpected '" + peek().text + "' after the command");
      return false;
    }
    return true;
  }

 private:
  // The program being built by program(), and where its last command is (for a comment on
  // the same line).
  struct Building {
    Program prog;
    Stream implicit;
    bool implicit_used = false;
    SourcePos first_loose{};
    int open = -1;  // index of the open explicit stream in prog.streams
    std::vector<std::string> comments;
    int last_stream = -2;  // -1: implicit
    std::size_t last_index = 0;
    int last_line = -1;
    int last_comment_line = -1;

    // The pending comments for an item starting at `line`; a blank line between a comment block
    // and what follows it is kept as the entry kBlankLine.
    std::vector<std::string> take_comments(int line) {
      if (!comments.empty() && line > last_comment_line + 1) comments.push_back(kBlankLine);
      std::vector<std::string> out = std::move(comments);
      comments.clear();
      return out;
    }
  };

  void comment(Building& b, const Token& tok) {
    if (tok.pos.line == b.last_line && b.last_stream != -2) {
      Command& c = b.last_stream == -1 ? b.implicit.commands[b.last_index]
                                       : b.prog.streams[b.last_stream].commands[b.last_index];
      c.trailing_comment = tok.text;
      c.has_trailing_comment = true;
    } else {
      if (!b.comments.empty() && tok.pos.line > b.last_comment_line + 1)
        b.comments.push_back(kBlankLine);
      b.comments.push_back(tok.text);
      b.last_comment_line = tok.pos.line;
    }
  }

  void open_stream(Building& b) {
    const Token start = peek();
    next();
    Stream s;
    s.pos = start.pos;
    if (b.open >= 0) {
      error(start.pos, "Stream blocks do not nest: Stream " +
                           std::to_string(b.prog.streams[b.open].id) + " opened at " +
                           where(b.prog.streams[b.open].pos) + " is not closed with '}'");
      b.open = -1;
    }
    if (!stream_header(s)) {
      recover();
      return;
    }
    s.comments_before = b.take_comments(start.pos.line);
    b.prog.streams.push_back(std::move(s));
    b.open = static_cast<int>(b.prog.streams.size()) - 1;
  }

  void close_stream(Building& b, const Token& tok) {
    if (b.open < 0) {
      error(tok.pos, "'}' without an open Stream block");
      return;
    }
    auto& s = b.prog.streams[b.open];
    s.end_pos = tok.pos;
    s.comments_at_end = b.take_comments(tok.pos.line);
    b.open = -1;
  }

  void add_command(Building& b) {
    Command c;
    if (!command(c)) {
      recover();
      return;
    }
    c.comments_before = b.take_comments(c.pos.line);
    for (auto& inner : inner_comments_) c.comments_before.push_back(std::move(inner));
    inner_comments_.clear();
    b.last_line = prev().pos.line;
    if (b.open >= 0) {
      auto& s = b.prog.streams[b.open];
      s.commands.push_back(std::move(c));
      b.last_stream = b.open;
      b.last_index = s.commands.size() - 1;
    } else {
      if (!b.implicit_used) b.first_loose = c.pos;
      b.implicit_used = true;
      b.implicit.commands.push_back(std::move(c));
      b.last_stream = -1;
      b.last_index = b.implicit.commands.size() - 1;
    }
  }

  Program finish(Building b) {
    Program& prog = b.prog;
    if (b.open >= 0) {
      auto& s = prog.streams[b.open];
      error(s.pos, "Stream " + std::to_string(s.id) + " is not closed with '}'");
      s.comments_at_end = std::move(b.comments);
      b.comments.clear();
    }
    if (b.implicit_used) {
      if (!prog.streams.empty()) {
        error(b.first_loose, "command outside a Stream block: once a program uses Stream blocks, "
                             "every command must be inside one");
      } else {
        prog.streams.push_back(std::move(b.implicit));
      }
    }
    prog.trailing_comments = std::move(b.comments);
    for (auto& s : prog.streams) {
      for (std::size_t i = 0; i < s.commands.size(); ++i) {
        s.commands[i].seq = s.first_seq + i;  // unsigned wrap is checked by the validator
      }
    }
    return std::move(prog);
  }

  const Token& peek(std::size_t ahead = 0) const {
    const std::size_t k = std::min(i_ + ahead, t_.size() - 1);
    return t_[k];
  }
  const Token& prev() const { return t_[i_ == 0 ? 0 : i_ - 1]; }
  bool at(Tok kind) const { return peek().kind == kind; }
  // Inside a command's parentheses comments are skipped and kept in inner_comments_ (the
  // command then carries them before itself).
  void next() {
    if (i_ + 1 < t_.size()) ++i_;
    while (in_command_ && t_[i_].kind == Tok::kComment && i_ + 1 < t_.size()) {
      inner_comments_.push_back(t_[i_].text);
      ++i_;
    }
  }
  struct InCommand {
    explicit InCommand(Parser& p) : parser(p) {
      parser.in_command_ = true;
      parser.inner_comments_.clear();
    }
    ~InCommand() { parser.in_command_ = false; }
    InCommand(const InCommand&) = delete;
    InCommand& operator=(const InCommand&) = delete;
    Parser& parser;
  };

  static std::string where(SourcePos p) {
    return std::to_string(p.line) + ":" + std::to_string(p.col);
  }

  void error(SourcePos pos, std::string message) {
    if (stopped_) return;
    if (diags_.size() + 1 >= kMaxDiagnostics) {
      diags_.push_back({file_, pos, "too many errors; stopping"});
      stopped_ = true;
      return;
    }
    diags_.push_back({file_, pos, std::move(message)});
  }
  // Reports at the current token unless the lexer already reported it.
  void error_here(std::string message) {
    if (at(Tok::kBad)) return;
    error(peek().pos, std::move(message) + got());
  }
  std::string got() const {
    const Token& t = peek();
    if (t.kind == Tok::kEnd) return ", got the end of the input";
    if (t.kind == Tok::kComment) return ", got a comment";
    return ", got '" + t.text + "'";
  }

  // Skips to the end of the broken command: past its ')' or to the next line that starts a
  // command, a Stream block or a '}'. Always terminates (reaches kEnd at worst).
  void recover() {
    while (!at(Tok::kEnd)) {
      const Token& t = peek();
      if (t.line_start && t.kind == Tok::kIdent &&
          (t.text == "Stream" || peek(1).kind == Tok::kLParen))
        return;
      if (t.line_start && t.kind == Tok::kRBrace) return;
      next();
      if (prev().kind == Tok::kRParen) return;
    }
  }

  bool integer(std::uint64_t& value, const char* what) {
    if (!at(Tok::kNumber)) {
      error_here(std::string("Stream: expected ") + what + " (e.g. 'Stream 3 seq 17 {')");
      return false;
    }
    const std::string& s = peek().text;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), value);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
      error(peek().pos, std::string("Stream: ") + what + " must be a non-negative integer that " +
                            "fits 64 bits, got '" + s + "'");
      return false;
    }
    next();
    return true;
  }

  bool stream_header(Stream& s) {
    if (!integer(s.id, "the stream number")) return false;
    if (!(at(Tok::kIdent) && peek().text == "seq")) {
      error_here("Stream: expected 'seq' after the stream number (e.g. 'Stream 3 seq 17 {')");
      return false;
    }
    next();
    if (!integer(s.first_seq, "the sequence number of the stream's first command")) return false;
    if (!at(Tok::kLBrace)) {
      error_here("Stream: expected '{' after the sequence number");
      return false;
    }
    next();
    return true;
  }

  // scalar := ['-'] ( NUMBER ['*' IDENT] | IDENT )
  bool scalar(Scalar& out, SourcePos& pos, bool& bare) {
    pos = peek().pos;
    bool negative = false;
    bare = false;
    if (at(Tok::kMinus)) {
      negative = true;
      next();
    }
    if (at(Tok::kNumber)) {
      out.coef = peek().number;
      next();
      if (at(Tok::kStar)) {
        next();
        if (!at(Tok::kIdent)) {
          error_here("expected a symbolic force after '*' (e.g. 0.04*F_stick)");
          return false;
        }
        out.symbol = peek().text;
        next();
      }
    } else if (at(Tok::kIdent)) {
      out.coef = 1.0;
      out.symbol = peek().text;
      bare = !negative;
      next();
    } else {
      error_here("expected a number or a symbolic force");
      return false;
    }
    if (negative) out.coef = -out.coef;
    return true;
  }

  // value := vector | IDENT ':' IDENT | scalar
  bool value(Raw& raw) {
    raw.arg.pos = peek().pos;
    if (at(Tok::kLAngle)) {
      next();
      raw.arg.form = Arg::Form::kVector;
      if (at(Tok::kRAngle)) {
        error(peek().pos, "empty vector '<>': write <x, y, z>");
        return false;
      }
      while (true) {
        Scalar s;
        SourcePos p;
        bool bare = false;
        if (!scalar(s, p, bare)) return false;
        raw.arg.scalars.push_back(std::move(s));
        if (at(Tok::kComma)) {
          next();
          continue;
        }
        if (at(Tok::kRAngle)) {
          next();
          return true;
        }
        error_here("expected ',' or '>' in a vector");
        return false;
      }
    }
    if (at(Tok::kIdent) && peek(1).kind == Tok::kColon) {
      raw.arg.form = Arg::Form::kLabel;
      raw.arg.text = peek().text;
      next();
      next();
      if (!at(Tok::kIdent)) {
        error_here("expected a reference frame label after ':' (e.g. tf1:KB)");
        return false;
      }
      raw.arg.frame = peek().text;
      next();
      return true;
    }
    if (at(Tok::kMinus) || at(Tok::kNumber) || at(Tok::kIdent)) {
      Scalar s;
      SourcePos p;
      if (!scalar(s, p, raw.bare)) return false;
      raw.arg.form = Arg::Form::kScalar;
      raw.arg.scalars.push_back(std::move(s));
      return true;
    }
    error_here("expected an argument (a number, a vector <x, y, z>, a label or a word)");
    return false;
  }

  bool command(Command& c) {
    const InCommand scope(*this);
    const Token name = peek();
    c.pos = name.pos;
    next();
    if (!op_from_name(name.text, c.op)) {
      std::string m = "unknown command '" + name.text + "'";
      const auto s = suggest_op(name.text);
      if (!s.empty()) m += " (did you mean '" + s + "'?)";
      error(name.pos, m);
      return false;
    }
    const auto& sig = signature(c.op);
    const std::string op = name.text;
    if (!at(Tok::kLParen)) {
      error_here(op + ": expected '(' after the construct name; form: " + sig.summary);
      return false;
    }
    next();
    std::vector<std::vector<Raw>> groups(1);
    std::vector<SourcePos> group_pos{peek().pos};
    if (at(Tok::kRParen)) {
      in_command_ = false;  // a comment after ')' belongs to the line, not inside the command
      next();
    } else {
      while (true) {
        Raw r;
        if (!value(r)) return false;
        groups.back().push_back(std::move(r));
        if (at(Tok::kComma)) {
          next();
          continue;
        }
        if (at(Tok::kSemi)) {
          next();
          groups.emplace_back();
          group_pos.push_back(peek().pos);
          continue;
        }
        if (at(Tok::kRParen)) {
          in_command_ = false;
          next();
          break;
        }
        error_here(op + ": expected ',', ';' or ')' after an argument; form: " + sig.summary);
        return false;
      }
    }
    return conform(c, sig, groups, group_pos);
  }

  // Matches the parsed groups to the construct's signature and fills the typed arguments.
  bool conform(Command& c, const Signature& sig, std::vector<std::vector<Raw>>& groups,
               const std::vector<SourcePos>& group_pos) {
    const std::string op = op_name(c.op);
    if (groups.size() != sig.groups.size()) {
      error(c.pos, op + ": expected " + std::to_string(sig.groups.size()) +
                       " ';'-separated group(s), got " + std::to_string(groups.size()) +
                       "; form: " + sig.summary);
      return false;
    }
    if (c.op == Op::kAssignMode) {
      Arg list;
      list.form = Arg::Form::kList;
      list.pos = group_pos[0];
      for (std::size_t i = 0; i < groups[0].size(); ++i) {
        const Raw& r = groups[0][i];
        if (!r.bare) {
          error(r.arg.pos, op + ": entry " + std::to_string(i + 1) +
                               " must be P (position) or F (force)");
          return false;
        }
        list.words.push_back(r.arg.scalars[0].symbol);
      }
      const auto m = check_arg(c.op, sig.groups[0][0], list);
      if (!m.empty()) {
        error(list.pos, m);
        return false;
      }
      c.args.push_back(std::move(list));
      c.groups = {1};
      return true;
    }
    bool ok = true;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const auto& specs = sig.groups[g];
      if (groups[g].size() != specs.size()) {
        error(group_pos[g], op + ": " +
                                (sig.groups.size() > 1 ? "group " + std::to_string(g + 1) + " "
                                                       : std::string()) +
                                "takes " + std::to_string(specs.size()) + " argument(s), got " +
                                std::to_string(groups[g].size()) + "; form: " + sig.summary);
        return false;
      }
      c.groups.push_back(static_cast<std::uint32_t>(specs.size()));
      for (std::size_t k = 0; k < specs.size(); ++k) {
        Arg a = to_slot(specs[k].slot, std::move(groups[g][k]));
        const auto m = check_arg(c.op, specs[k], a);
        if (!m.empty()) {
          error(a.pos, m);
          ok = false;
        }
        c.args.push_back(std::move(a));
      }
    }
    return ok;
  }

  static Arg to_slot(Slot slot, Raw raw) {
    Arg a = std::move(raw.arg);
    if (!raw.bare) return a;
    std::string ident = a.scalars[0].symbol;
    switch (slot) {
      case Slot::kNumber:
      case Slot::kForceScalar:
        return a;  // a symbol {1, ident}; check_arg decides whether it is allowed
      case Slot::kVector:
      case Slot::kForceVector:
      case Slot::kNewLabel:
      case Slot::kFramedLabel:
      case Slot::kFrameRef:
      case Slot::kFeatureLabel:
        a.form = Arg::Form::kLabel;
        break;
      case Slot::kFeatureType:
      case Slot::kSelection:
        a.form = Arg::Form::kWord;
        break;
    }
    a.scalars.clear();
    a.text = std::move(ident);
    return a;
  }

  std::vector<Token> t_;
  std::vector<Diagnostic>& diags_;
  const std::string& file_;
  std::size_t i_ = 0;
  bool stopped_ = false;
  bool in_command_ = false;
  std::vector<std::string> inner_comments_;
};

// Source order (lexer and parser report separately), capped at kMaxDiagnostics.
void finish(std::vector<Diagnostic>& d) {
  std::stable_sort(d.begin(), d.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return a.pos.line != b.pos.line ? a.pos.line < b.pos.line : a.pos.col < b.pos.col;
  });
  if (d.size() > kMaxDiagnostics) {
    d.resize(kMaxDiagnostics - 1);
    d.push_back({d.back().file, d.back().pos, "too many errors; stopping"});
  }
}

}  // namespace

ParseResult parse(std::string_view text, const std::string& file) {
  ParseResult result;
  auto tokens = Lexer(text, result.diagnostics, file).run();
  Parser parser(std::move(tokens), result.diagnostics, file);
  result.program = parser.program();
  finish(result.diagnostics);
  return result;
}

CommandParseResult parse_command(std::string_view text) {
  CommandParseResult result;
  const std::string file;
  auto tokens = Lexer(text, result.diagnostics, file).run();
  Parser parser(std::move(tokens), result.diagnostics, file);
  Command c;
  if (parser.single_command(c) && result.diagnostics.empty()) result.command = std::move(c);
  finish(result.diagnostics);
  return result;
}

}  // namespace teleprog::lang
