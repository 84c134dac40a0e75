#pragma once
// Builders of command-language ASTs (common/lang/ast.h) in the forms the parser produces, so
// generated commands print as canonical text and map losslessly to the wire. Every builder
// returns a shape-valid command (lang::check_shape); a violation is a bug and throws
// std::logic_error.

#include "common/lang/ast.h"

#include <array>
#include <string>
#include <vector>

namespace teleprog::cmdgen::build {

/// A number or coef * symbol (symbol "" for a plain number).
lang::Scalar scalar(double coef, const std::string& symbol = "");
/// A plain number argument.
lang::Arg number(double value);
/// A force scalar argument (number or coef * symbol).
lang::Arg force_scalar(const lang::Scalar& s);
/// A 3-vector argument; the zero vector is written with the seed's shorthand `0`.
lang::Arg vector(const std::array<lang::Scalar, 3>& v);
lang::Arg vector(double x, double y, double z);
/// A label, optionally with its reference frame ("tf1:KB").
lang::Arg label(const std::string& text, const std::string& frame = "");
/// A feature word (vertex, edge, face).
lang::Arg word(const std::string& text);

/// Checks the shape and returns the command. @throws std::logic_error on a shape violation.
lang::Command make(lang::Op op, std::vector<lang::Arg> args, std::vector<std::uint32_t> groups);

lang::Command assign_mode(const std::array<bool, 6>& force);
lang::Command force(const lang::Arg& f, const lang::Arg& tau);
lang::Command time(double t_s);
lang::Command guard(lang::Op guard_op, const lang::Arg& a, const lang::Arg& b);
lang::Command move(const lang::Arg& p, const lang::Arg& o);
lang::Command slide(const lang::Arg& p);
lang::Command pivot(const std::string& feature1, const std::string& feature2, double dim_m,
                    const lang::Arg& o);
lang::Command label_vector(const std::string& name, double x, double y, double z);
lang::Command create_frame(const std::string& name, const std::string& origin,
                           const std::string& x, const std::string& y, const std::string& z,
                           const std::string& ref = "KB");
lang::Command assign_frame(const std::string& name);
lang::Command contact(const std::string& feature1, const std::string& feature2);
lang::Command tolerance(double eps_p_m, double eps_o_rad, double max_p_m, double max_o_rad);
lang::Command grasp(const std::string& feature1, const std::string& feature2);
lang::Command release();
lang::Command insert(const std::string& peg, const std::string& hole, double ax, double ay,
                     double az, double depth_m, double clearance_m);

}  // namespace teleprog::cmdgen::build
