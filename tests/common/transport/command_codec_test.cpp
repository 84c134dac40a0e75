#include "common/transport/command_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace teleprog::transport {
namespace {

using Kind = CommandArg::Kind;

CommandArg vector_arg(std::vector<Scalar> scalars) {
  CommandArg a;
  a.kind = Kind::kVector;
  a.scalars = std::move(scalars);
  return a;
}

CommandArg text_arg(Kind kind, std::string text, std::string frame = "") {
  CommandArg a;
  a.kind = kind;
  a.text = std::move(text);
  a.frame = std::move(frame);
  return a;
}

WireCommand command(std::uint64_t seq, std::string op, std::vector<CommandArg> args,
                    std::vector<std::uint32_t> groups = {}) {
  WireCommand c;
  c.seq = seq;
  c.op = std::move(op);
  c.args = std::move(args);
  c.groups = std::move(groups);
  return c;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Field by field, numbers compared bit for bit (lossless means exactly, not within a tolerance).
void expect_identical(const CommandStream& a, const CommandStream& b) {
  EXPECT_EQ(a.stream_id, b.stream_id);
  EXPECT_EQ(a.first_seq, b.first_seq);
  EXPECT_EQ(a.closes_stream, b.closes_stream);
  EXPECT_EQ(a.retransmission, b.retransmission);
  ASSERT_EQ(a.commands.size(), b.commands.size());
  for (std::size_t i = 0; i < a.commands.size(); ++i) {
    const auto& x = a.commands[i];
    const auto& y = b.commands[i];
    EXPECT_EQ(x.seq, y.seq);
    EXPECT_EQ(x.op, y.op);
    EXPECT_EQ(x.groups, y.groups);
    ASSERT_EQ(x.args.size(), y.args.size());
    for (std::size_t j = 0; j < x.args.size(); ++j) {
      EXPECT_EQ(x.args[j].kind, y.args[j].kind);
      EXPECT_EQ(x.args[j].text, y.args[j].text);
      EXPECT_EQ(x.args[j].frame, y.args[j].frame);
      ASSERT_EQ(x.args[j].scalars.size(), y.args[j].scalars.size());
      for (std::size_t k = 0; k < x.args[j].scalars.size(); ++k) {
        EXPECT_TRUE(same_bits(x.args[j].scalars[k].coef, y.args[j].scalars[k].coef))
            << x.args[j].scalars[k].coef << " came back as " << y.args[j].scalars[k].coef;
        EXPECT_EQ(x.args[j].scalars[k].symbol, y.args[j].scalars[k].symbol);
      }
    }
  }
}

CommandStream round_trip(const CommandStream& s) {
  const auto unpacked = unpack_stream_body(pack_stream_body(s));
  EXPECT_TRUE(unpacked.stream) << unpacked.error;
  return unpacked.stream ? *unpacked.stream : CommandStream{};
}

CommandStream seed_like_stream() {
  CommandStream s;
  s.stream_id = 3;
  s.first_seq = 17;
  s.closes_stream = false;
  s.retransmission = true;
  s.commands.push_back(command(17, "AssignMode", {text_arg(Kind::kList, "P,P,F,F,P,P")}));
  s.commands.push_back(command(18, "Force", {vector_arg({{0, ""}, {0, ""}, {-1, "F_slide"}}),
                                             CommandArg{}}));
  s.commands.push_back(command(19, "GuardForce", {CommandArg{}, vector_arg({{0.04, "F_stick"}, {0, ""}, {0, ""}})}));
  s.commands.push_back(command(20, "CreateFrame",
                               {text_arg(Kind::kLabel, "tf1", "KB"), text_arg(Kind::kLabel, "cp1", "KB"),
                                text_arg(Kind::kLabel, "x1", "KB"), text_arg(Kind::kLabel, "y1", "KB"),
                                text_arg(Kind::kLabel, "z1", "KB")},
                               {1, 1, 1, 2}));
  s.commands.push_back(command(21, "Pivot", {text_arg(Kind::kWord, "edge"), text_arg(Kind::kWord, "face"),
                                             [] { CommandArg a; a.scalars = {{0.04, ""}}; return a; }(),
                                             vector_arg({{-0.3, ""}, {0, ""}, {0, ""}})},
                               {2, 1, 1}));
  return s;
}

TEST(CommandCodec, SeedFormsRoundTripExactly) {
  const auto s = seed_like_stream();
  expect_identical(s, round_trip(s));
}

TEST(CommandCodec, AQuantisedMoveTakesAFewBytesNotAHundred) {
  CommandStream s;
  s.stream_id = 1;
  s.first_seq = 1;
  s.commands.push_back(command(1, "Move", {vector_arg({{0.03988, ""}, {0.00293, ""}, {-0.12421, ""}}),
                                           vector_arg({{-0.00003, ""}, {0.00059, ""}, {-0.00251, ""}})}));
  const auto body = pack_stream_body(s);
  // 4 bytes of stream header; op 1, counts 1, two argument heads 2, six numbers of <= 3 bytes.
  EXPECT_LE(body.size(), 4u + 4u + 18u);
  expect_identical(s, round_trip(s));
}

TEST(CommandCodec, NumbersThatAreNotShortDecimalsStillRoundTripBitForBit) {
  CommandStream s;
  s.stream_id = 1;
  s.first_seq = 1;
  std::vector<Scalar> odd;
  for (double v : {1.0 / 3.0, -0.0, 0.0, 1e300, -1e-300, 4.9e-324, 0.1, 123456789012345.0,
                   std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN(), 9.0e15, -9.1e15, 2.5e-15}) {
    odd.push_back({v, ""});
  }
  for (std::size_t i = 0; i < odd.size(); i += 6) {
    std::vector<Scalar> part(odd.begin() + static_cast<std::ptrdiff_t>(i),
                             odd.begin() + static_cast<std::ptrdiff_t>(std::min(i + 6, odd.size())));
    s.commands.push_back(command(1 + s.commands.size(), "Move", {vector_arg(part)}));
  }
  expect_identical(s, round_trip(s));
}

TEST(CommandCodec, EverySelectionListOfOneToSixEntriesRoundTripsInAtMostTwoBytes) {
  for (int n = 1; n <= 6; ++n) {
    for (int mask = 0; mask < (1 << n); ++mask) {
      std::string text;
      for (int i = 0; i < n; ++i) text += std::string(i > 0 ? "," : "") + ((mask >> i & 1) ? "F" : "P");
      CommandStream s;
      s.commands.push_back(command(0, "AssignMode", {text_arg(Kind::kList, text)}));
      const auto body = pack_stream_body(s);
      // Stream header 4, op + counts + argument head 3, the list <= 2, the empty frame 1.
      EXPECT_LE(body.size(), 4u + 3u + 2u + 1u) << text;
      expect_identical(s, round_trip(s));
    }
  }
}

TEST(CommandCodec, UnknownWordsLongStringsAndGapsInSequenceNumbersRoundTrip) {
  CommandStream s;
  s.stream_id = 1ULL << 40;
  s.first_seq = 5;
  s.commands.push_back(command(5, "NotAnOp", {text_arg(Kind::kWord, std::string(300, 'x'), "frame")}));
  s.commands.push_back(command(9, "Insert", {text_arg(Kind::kLabel, "peg"), text_arg(Kind::kLabel, "hole")},
                               {2}));
  s.commands.push_back(command(3, "P,F,Q", {text_arg(Kind::kList, "P,F,")}));
  expect_identical(s, round_trip(s));
}

TEST(CommandCodec, SeededRandomStreamsRoundTripExactly) {
  std::mt19937_64 rng(20261214);
  std::uniform_int_distribution<int> small(0, 5);
  std::uniform_real_distribution<double> value(-2.0, 2.0);
  const auto& words = codec_dictionary();
  for (int trial = 0; trial < 500; ++trial) {
    CommandStream s;
    s.stream_id = rng() % 1000;
    s.first_seq = rng() % 100000;
    s.closes_stream = rng() % 2;
    s.retransmission = rng() % 2;
    const int n = small(rng) * 3;
    for (int i = 0; i < n; ++i) {
      WireCommand c;
      c.seq = s.first_seq + static_cast<std::uint64_t>(i) + (rng() % 7 == 0 ? 1 : 0);
      c.op = words[rng() % words.size()];
      const int args = small(rng) * 2;
      for (int j = 0; j < args; ++j) {
        CommandArg a;
        a.kind = static_cast<Kind>(rng() % 5);
        const int scalars = small(rng);
        for (int k = 0; k < scalars; ++k) {
          const double v = rng() % 2 ? std::round(value(rng) * 1e5) / 1e5 : value(rng);
          a.scalars.push_back({v, rng() % 4 == 0 ? words[rng() % words.size()] : ""});
        }
        if (rng() % 2) a.text = rng() % 2 ? words[rng() % words.size()] : "lbl" + std::to_string(rng() % 50);
        if (rng() % 3 == 0) a.frame = "KB";
        c.args.push_back(std::move(a));
      }
      if (args > 0 && rng() % 2) c.groups = {static_cast<std::uint32_t>(args)};
      s.commands.push_back(std::move(c));
    }
    expect_identical(s, round_trip(s));
  }
}

TEST(CommandCodec, EveryTruncationIsRejectedWithItsByteOffset) {
  const auto body = pack_stream_body(seed_like_stream());
  for (std::size_t n = 0; n < body.size(); ++n) {
    const std::vector<std::uint8_t> cut(body.begin(), body.begin() + static_cast<std::ptrdiff_t>(n));
    const auto r = unpack_stream_body(cut);
    EXPECT_FALSE(r.stream) << "a body cut to " << n << " bytes was accepted";
    EXPECT_EQ(r.error.rfind("byte ", 0), 0u) << r.error;
  }
}

TEST(CommandCodec, TrailingBytesAreRejected) {
  auto body = pack_stream_body(seed_like_stream());
  body.push_back(0);
  const auto r = unpack_stream_body(body);
  EXPECT_FALSE(r.stream);
  EXPECT_NE(r.error.find("1 trailing bytes"), std::string::npos) << r.error;
}

TEST(CommandCodec, CountsBeyondTheIdlBoundsAreRejectedNamingTheBound) {
  // stream 1, seq 1, flags 1, 129 commands (varint 0x81 0x01).
  const auto r = unpack_stream_body({1, 1, 1, 0x81, 0x01});
  EXPECT_FALSE(r.stream);
  EXPECT_NE(r.error.find("129 commands exceed the IDL bound of 128"), std::string::npos) << r.error;
  // One command "Move" (dictionary code 14) with 13 arguments (nibble 15 + varint 13).
  const auto args = unpack_stream_body({1, 1, 1, 1, 14, 15, 13});
  EXPECT_NE(args.error.find("13 arguments exceed the IDL bound of 12"), std::string::npos) << args.error;
}

TEST(CommandCodec, AnUnknownArgumentKindIsRejected) {
  // One "Move" with one argument whose kind is 6.
  const auto r = unpack_stream_body({1, 1, 1, 1, 14, 1, 6});
  EXPECT_FALSE(r.stream);
  EXPECT_EQ(r.error, "byte 7: unknown argument kind 6");
}

TEST(CommandCodec, AnOverLongVarintIsRejected) {
  std::vector<std::uint8_t> bytes(11, 0xff);
  const auto r = unpack_stream_body(bytes);
  EXPECT_FALSE(r.stream);
  EXPECT_NE(r.error.find("over-long varint in stream id"), std::string::npos) << r.error;
}

TEST(CommandCodec, RandomBytesNeverCrashAndEveryRejectionHasAnOffset) {
  std::mt19937 rng(7);
  const auto valid = pack_stream_body(seed_like_stream());
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<std::uint8_t> bytes = valid;
    if (trial % 2 == 0) {
      bytes.resize(rng() % 64);
      for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
    } else {
      for (int k = 0; k < 3; ++k) bytes[rng() % bytes.size()] = static_cast<std::uint8_t>(rng());
    }
    const auto r = unpack_stream_body(bytes);
    if (!r.stream) {
      EXPECT_EQ(r.error.rfind("byte ", 0), 0u) << r.error;
    }
  }
}

}  // namespace
}  // namespace teleprog::transport
