#pragma once
// A command-line mistake as one located line, as every other bad input is: which command, what
// is wrong, and the nearest right spelling where there is one ("did you mean --seed?").
#include <CLI/CLI.hpp>

#include <string>

namespace rarl::cli {

// `app`: the whole command line's parser after parse() threw `error` on argv.
std::string usage_error(const CLI::App& app, const CLI::ParseError& error, int argc, const char* const* argv);

}  // namespace rarl::cli
