#include "common/transport/detail/byte_codec.h"

#include <cmath>
#include <cstring>

namespace teleprog::transport::detail {
namespace {

constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7,
                             1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14};
constexpr std::uint64_t kRawNumber = 15;

}  // namespace

void ByteWriter::varint(std::uint64_t v) {
  while (v >= 0x80) {
    out_.push_back(static_cast<std::uint8_t>(v | 0x80));
    v >>= 7;
  }
  out_.push_back(static_cast<std::uint8_t>(v));
}

void ByteWriter::number(double v) {
  // The first decimal exponent at which m / 10^e reproduces v bit for bit; -0 and non-finite
  // values go raw.
  if (std::isfinite(v) && !(v == 0.0 && std::signbit(v))) {
    for (std::uint64_t e = 0; e < kRawNumber; ++e) {
      const double scaled = v * kPow10[e];
      if (std::fabs(scaled) >= 9.0e15) break;
      const double m = std::round(scaled);
      if (m / kPow10[e] != v) continue;
      const auto mi = static_cast<std::int64_t>(m);
      const std::uint64_t zz = (static_cast<std::uint64_t>(mi) << 1) ^ static_cast<std::uint64_t>(mi >> 63);
      varint(zz << 4 | e);
      return;
    }
  }
  varint(kRawNumber);
  raw(v);
}

void ByteWriter::raw(double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  for (int i = 0; i < 8; ++i) byte(static_cast<std::uint8_t>(bits >> (8 * i)));
}

void ByteWriter::string(const std::string& s, const Dictionary& d) {
  if (s.empty()) return varint(0);
  for (std::size_t i = 0; i < d.words.size(); ++i) {
    if (d.words[i] == s) return varint(i + 1);
  }
  varint(d.first_literal_code() + s.size());
  out_.insert(out_.end(), s.begin(), s.end());
}

bool ByteReader::fail(const std::string& what) {
  if (error_.empty()) error_ = "byte " + std::to_string(pos_) + ": " + what;
  return false;
}

bool ByteReader::byte(std::uint8_t& b, const char* what) {
  if (pos_ >= in_.size()) return fail(std::string("truncated ") + what);
  b = in_[pos_++];
  return true;
}

bool ByteReader::varint(std::uint64_t& v, const char* what) {
  v = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    std::uint8_t b = 0;
    if (!byte(b, what)) return false;
    v |= static_cast<std::uint64_t>(b & 0x7f) << shift;
    if ((b & 0x80) == 0) return true;
  }
  return fail(std::string("over-long varint in ") + what);
}

bool ByteReader::zigzag(std::int64_t& v, const char* what) {
  std::uint64_t zz = 0;
  if (!varint(zz, what)) return false;
  v = static_cast<std::int64_t>(zz >> 1) ^ -static_cast<std::int64_t>(zz & 1);
  return true;
}

bool ByteReader::number(double& v) {
  std::uint64_t code = 0;
  if (!varint(code, "number")) return false;
  const std::uint64_t e = code & 0xf;
  if (e == kRawNumber) {
    if (code != kRawNumber) return fail("malformed raw number tag");
    return raw(v, "number");
  }
  const std::uint64_t zz = code >> 4;
  const auto m = static_cast<std::int64_t>(zz >> 1) ^ -static_cast<std::int64_t>(zz & 1);
  v = static_cast<double>(m) / kPow10[e];
  return true;
}

bool ByteReader::raw(double& v, const char* what) {
  std::uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) {
    std::uint8_t b = 0;
    if (!byte(b, what)) return false;
    bits |= static_cast<std::uint64_t>(b) << (8 * i);
  }
  std::memcpy(&v, &bits, sizeof v);
  return true;
}

bool ByteReader::string(std::string& s, const Dictionary& d, std::optional<std::uint64_t>* extra) {
  std::uint64_t v = 0;
  if (!varint(v, "string")) return false;
  s.clear();
  if (extra != nullptr) extra->reset();
  if (v == 0) return true;
  if (v <= d.words.size()) {
    s = d.words[v - 1];
    return true;
  }
  if (v < d.first_literal_code()) {
    if (extra == nullptr) return fail("unknown string code " + std::to_string(v));
    *extra = v - d.first_extra_code();
    return true;
  }
  const std::uint64_t length = v - d.first_literal_code();
  if (length > in_.size() - pos_) {
    return fail("string of " + std::to_string(length) + " bytes runs past the end");
  }
  s.assign(reinterpret_cast<const char*>(in_.data() + pos_), length);
  pos_ += length;
  return true;
}

bool ByteReader::count(std::uint8_t nibble, std::uint64_t& n, std::uint64_t bound, const char* what) {
  n = nibble;
  if (nibble == 15 && !varint(n, what)) return false;
  if (n > bound) {
    return fail(std::to_string(n) + " " + what + " exceed the IDL bound of " + std::to_string(bound));
  }
  return true;
}

}  // namespace teleprog::transport::detail
