#pragma once
// Canonical text of the command language. parse(print(p)) is equivalent to p (lossless: numbers
// are printed in the shortest form that reads back to the same double, bit for bit).

#include "common/lang/ast.h"

#include <string>

namespace teleprog::lang {

/// Shortest decimal text that reads back to exactly `value` (e.g. "0.05", "1e-05", "-0").
/// Precondition: value is finite.
std::string format_number(double value);
/// "-F_slide", "0.04*F_stick", "0.3".
std::string format_scalar(const Scalar& scalar);
/// One argument as written: "<0, 0.05, 0>", "0", "tf1:KB", "edge", "P, P, F, F, P, P".
std::string format_arg(const Arg& arg);
/// One command on one line, without comments or newline: "Slide (<0, 0.05, 0>)".
std::string print(const Command& command);
/// The whole program: comments kept, one command per line, Stream blocks indented by two
/// spaces, a blank line between streams, a final newline.
std::string print(const Program& program);

}  // namespace teleprog::lang
