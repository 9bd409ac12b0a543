#include "cli/usage_error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <regex>
#include <string_view>
#include <vector>

#include "util/suggest.hpp"

namespace rarl::cli {
namespace {

// The command being parsed: the deepest subcommand the command line named.
const CLI::App& command_of(const CLI::App& app, int argc, const char* const* argv) {
  const CLI::App* at = &app;
  for (int i = 1; i < argc; ++i) {
    const CLI::App* next = nullptr;
    for (const CLI::App* sub : at->get_subcommands([](const CLI::App*) { return true; }))
      if (sub->get_name() == argv[i]) next = sub;
    if (!next) break;
    at = next;
  }
  return *at;
}

// "rarl assembly solve" (the top-level parser is named after argv[0]: not shown).
std::string path_of(const CLI::App& command) {
  std::string path;
  for (const CLI::App* a = &command; a->get_parent(); a = a->get_parent()) path = " " + a->get_name() + path;
  return "rarl" + path;
}

std::vector<std::string> option_names(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::Option* o : command.get_options())
    for (const std::string& n : o->get_lnames()) names.push_back("--" + n);
  return names;
}

std::vector<std::string> command_names(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::App* sub : command.get_subcommands([](const CLI::App*) { return true; })) names.push_back(sub->get_name());
  return names;
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const auto near = nearest(word, candidates);
  return near ? fmt::format("; did you mean {}?", *near) : "";
}

// CLI11's message on one line.
std::string one_line(std::string text) {
  for (size_t at; (at = text.find('\n')) != std::string::npos;) text.replace(at, 1, "; ");
  return text;
}

}  // namespace

std::string usage_error(const CLI::App& app, const CLI::ParseError& error, int argc, const char* const* argv) {
  const CLI::App& command = command_of(app, argc, argv);
  const std::string where = path_of(command), help = fmt::format(" (see `{} --help`)", where);
  const std::string what = error.what();
  // A command that is not one: the first word after the deepest command named.
  if (!command.get_subcommands([](const CLI::App*) { return true; }).empty() && what.find("subcommand") != std::string::npos) {
    int i = 1;
    for (const CLI::App* a = &command; a != &app; a = a->get_parent()) ++i;
    if (i < argc && argv[i][0] != '-')
      return fmt::format("error: {}: unknown command '{}'{} (expected one of {}){}", where, argv[i],
                         did_you_mean(argv[i], command_names(command)), join_alternatives(command_names(command)), help);
    return fmt::format("error: {}: a command is required (one of {}){}", where, join_alternatives(command_names(command)), help);
  }
  // Arguments nobody takes: an option misspelt, or a word too many.
  if (dynamic_cast<const CLI::ExtrasError*>(&error)) {
    const std::vector<std::string> known = option_names(command);
    for (int i = 1; i < argc; ++i) {
      const std::string_view word = argv[i];
      if (word.rfind("--", 0) != 0) continue;
      const std::string name(word.substr(0, word.find('=')));
      if (std::find(known.begin(), known.end(), name) == known.end())
        return fmt::format("error: {}: unknown option {}{}{}", where, name, did_you_mean(name, known), help);
    }
    static const std::regex not_expected("The following argument(s were| was) not expected: (.*)");
    std::smatch m;
    if (std::regex_search(what, m, not_expected))
      return fmt::format("error: {}: unexpected argument{} {}{}", where, m[1].str() == " was" ? "" : "s", m[2].str(), help);
  }
  // A value outside its set: `--mode: singel not in {single,adversarial}`.
  static const std::regex not_in("^(-[-\\w]+): (.*) not in \\{(.*)\\}$");
  std::smatch m;
  if (std::regex_search(what, m, not_in)) {
    std::vector<std::string> choices;
    const std::string list = m[3].str();
    for (size_t begin = 0; begin <= list.size();) {
      const size_t comma = std::min(list.find(',', begin), list.size());
      choices.push_back(list.substr(begin, comma - begin));
      begin = comma + 1;
    }
    return fmt::format("error: {} {}: '{}' is not one of {}{}{}", where, m[1].str(), m[2].str(), join_alternatives(choices),
                       did_you_mean(m[2].str(), choices), help);
  }
  return fmt::format("error: {}: {}{}", where, one_line(what), help);
}

}  // namespace rarl::cli
