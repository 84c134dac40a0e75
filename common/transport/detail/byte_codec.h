#pragma once
// The byte-level primitives of the link's compact encodings (command_codec.h for a command
// stream's body, message_codec.h for the other messages on slow links): varints, decimal-exact
// numbers, raw IEEE doubles and dictionary strings. Internal to tp_transport.
//   varint  := little-endian base-128, at most 10 bytes
//   number  := varint (zigzag(m) << 4 | e) for the value m / 10^e (e <= 14, exact to the bit),
//              or varint 15 followed by the 8 little-endian bytes of the IEEE double
//   raw     := the 8 little-endian bytes of the IEEE double
//   string  := varint v: 0 "", 1..D a word of the caller's dictionary, then `extra_codes` codes
//              the caller interprets, then a literal: the byte length (v - first literal code)
//              and the bytes.
// Reading never throws and never reads past the end; the first error names the byte offset.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::transport::detail {

/// A dictionary of words sent as one code, and how many codes follow it before the literals.
struct Dictionary {
  const std::vector<std::string>& words;
  std::uint64_t extra_codes = 0;
  std::uint64_t first_extra_code() const { return words.size() + 1; }
  std::uint64_t first_literal_code() const { return first_extra_code() + extra_codes; }
};

class ByteWriter {
 public:
  void byte(std::uint8_t b) { out_.push_back(b); }
  void varint(std::uint64_t v);
  void zigzag(std::int64_t v) { varint((static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63)); }
  void number(double v);
  void raw(double v);
  /// A dictionary word, else a literal (extra codes are the caller's: write them with varint).
  void string(const std::string& s, const Dictionary& d);
  std::size_t size() const { return out_.size(); }
  std::vector<std::uint8_t> take() { return std::move(out_); }

 private:
  std::vector<std::uint8_t> out_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::vector<std::uint8_t>& bytes) : in_(bytes) {}

  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  bool at_end() const { return pos_ == in_.size(); }
  std::size_t pos() const { return pos_; }
  std::size_t size() const { return in_.size(); }
  /// Consumes the rest (a nested body read by another decoder).
  void skip_rest() { pos_ = in_.size(); }

  /// Records the first error ("byte N: what"); always false.
  bool fail(const std::string& what);
  bool byte(std::uint8_t& b, const char* what);
  bool varint(std::uint64_t& v, const char* what);
  bool zigzag(std::int64_t& v, const char* what);
  bool number(double& v);
  bool raw(double& v, const char* what);
  /// A string of `d`. An extra code is returned in `extra` (s left empty); without `extra` an
  /// extra code is an error.
  bool string(std::string& s, const Dictionary& d, std::optional<std::uint64_t>* extra = nullptr);
  /// n = nibble, or a varint when the nibble is 15; fails beyond `bound`.
  bool count(std::uint8_t nibble, std::uint64_t& n, std::uint64_t bound, const char* what);

 private:
  const std::vector<std::uint8_t>& in_;
  std::size_t pos_ = 0;
  std::string error_;
};

}  // namespace teleprog::transport::detail
