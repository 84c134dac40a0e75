#pragma once
// Shared helpers of the command-language tests: seeded random ASTs covering every construct and
// every argument form, and the text of the example programs.

#include "common/lang/ast.h"
#include "common/lang/signature.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace teleprog::lang::testing {

inline std::string read_source_file(const std::string& relative) {
  std::ifstream in(std::string(TELEPROG_SOURCE_DIR) + "/" + relative, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A finite double drawn to exercise printing: small integers, plain decimals, extremes,
/// negative zero and uniformly random bit patterns.
inline double random_number(std::mt19937_64& rng) {
  switch (rng() % 6) {
    case 0: return static_cast<double>(static_cast<int>(rng() % 21) - 10);
    case 1: return std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
    case 2: return -0.0;
    case 3: return (rng() % 2 ? 1.0 : -1.0) * std::ldexp(1.0, static_cast<int>(rng() % 2000) - 1000);
    default: {
      double d = 0.0;
      do {
        const std::uint64_t bits = rng();
        std::memcpy(&d, &bits, sizeof d);
      } while (!std::isfinite(d));
      return d;
    }
  }
}

inline std::string random_identifier(std::mt19937_64& rng) {
  static const char* kFirst = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ_";
  static const char* kRest = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ_0123456789";
  std::string s(1, kFirst[rng() % 53]);
  const auto n = rng() % 8;
  for (std::uint64_t i = 0; i < n; ++i) {
    s += kRest[rng() % 63];
    if (rng() % 7 == 0) s += std::string(".") + kRest[rng() % 63];  // dotted model names
  }
  return s;
}

/// random_number() within the magnitude limit |x| <= max_abs of an argument (by rejection, so
/// the tiny numbers and random bit patterns stay).
inline double random_number_within(std::mt19937_64& rng, double max_abs) {
  double x = random_number(rng);
  while (std::abs(x) > max_abs) x = random_number(rng);
  return x;
}

inline Scalar random_scalar(std::mt19937_64& rng, bool symbolic, Quantity quantity) {
  Scalar s;
  s.coef = random_number_within(rng, limit_of(quantity).max_abs);
  if (symbolic && rng() % 2) {
    const auto& table = symbolic_forces();
    s.symbol = table[rng() % table.size()].name;
    if (rng() % 3 == 0) s.coef = rng() % 2 ? 1.0 : -1.0;
  }
  return s;
}

inline Arg random_arg(std::mt19937_64& rng, const SlotSpec& spec) {
  const Slot slot = spec.slot;
  Arg a;
  switch (slot) {
    case Slot::kNumber:
    case Slot::kForceScalar:
      a.form = Arg::Form::kScalar;
      a.scalars.push_back(random_scalar(rng, slot == Slot::kForceScalar, spec.quantity));
      break;
    case Slot::kVector:
    case Slot::kForceVector: {
      const auto pick = rng() % 4;
      if (pick == 0) {
        a.form = Arg::Form::kScalar;
        a.scalars.push_back({rng() % 2 ? 0.0 : -0.0, ""});
      } else if (pick == 1 && slot == Slot::kVector) {
        a.form = Arg::Form::kLabel;
        a.text = random_identifier(rng);
      } else {
        a.form = Arg::Form::kVector;
        for (int i = 0; i < 3; ++i) a.scalars.push_back(random_scalar(rng, slot == Slot::kForceVector, spec.quantity));
      }
      break;
    }
    case Slot::kNewLabel:
    case Slot::kFrameRef:
    case Slot::kFeatureLabel:
      a.form = Arg::Form::kLabel;
      a.text = random_identifier(rng);
      break;
    case Slot::kFramedLabel:
      a.form = Arg::Form::kLabel;
      a.text = random_identifier(rng);
      a.frame = random_identifier(rng);
      break;
    case Slot::kFeatureType: {
      static const char* kTypes[] = {"vertex", "edge", "face"};
      a.form = Arg::Form::kWord;
      a.text = kTypes[rng() % 3];
      break;
    }
    case Slot::kSelection:
      a.form = Arg::Form::kList;
      for (int i = 0; i < 6; ++i) a.words.push_back(rng() % 2 ? "P" : "F");
      break;
  }
  return a;
}

/// A shape-valid command of construct `op` with random arguments.
inline Command random_command(std::mt19937_64& rng, Op op) {
  Command c;
  c.op = op;
  for (const auto& group : signature(op).groups) {
    c.groups.push_back(static_cast<std::uint32_t>(group.size()));
    for (const auto& spec : group) c.args.push_back(random_arg(rng, spec));
  }
  return c;
}

inline Command random_command(std::mt19937_64& rng) {
  return random_command(rng, static_cast<Op>(rng() % kOpCount));
}

/// A program of 1-4 explicit streams with contiguous seq numbers, or one implicit stream.
inline Program random_program(std::mt19937_64& rng) {
  Program p;
  const bool implicit = rng() % 4 == 0;
  const auto streams = implicit ? 1 : 1 + rng() % 4;
  std::uint64_t seq = 1 + rng() % 1000;
  if (implicit) seq = 1;
  std::uint64_t id = implicit ? 1 : 1 + rng() % 50;
  for (std::uint64_t s = 0; s < streams; ++s) {
    Stream st;
    st.implicit = implicit;
    st.id = id++;
    st.first_seq = seq;
    const auto n = (implicit ? 1 : 0) + rng() % 8;  // an implicit stream is never empty
    for (std::uint64_t i = 0; i < n; ++i) {
      Command c = random_command(rng);
      c.seq = seq++;
      if (rng() % 5 == 0) c.comments_before.push_back(" note " + std::to_string(i));
      st.commands.push_back(std::move(c));
    }
    p.streams.push_back(std::move(st));
  }
  return p;
}

}  // namespace teleprog::lang::testing
