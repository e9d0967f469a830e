// The command-line steps every kdpack program shares, around a cxxopts spec it declares:
// parse, print --help, reject stray arguments, and turn cxxopts' errors into the
// std::invalid_argument the programs report as "<program>: <message> (see --help)".
#pragma once

#include <optional>

#include <cxxopts.hpp>

namespace kdpack::tools {

/// Parses argv with `spec`, which must declare "h,help". After --help, prints spec.help() on
/// stdout and returns nullopt. Throws std::invalid_argument on an unknown option, a bad value
/// (`--kt abc`) or an argument no option or positional took.
std::optional<cxxopts::ParseResult> parse_command_line(cxxopts::Options& spec, int argc,
                                                       char** argv);

} // namespace kdpack::tools
