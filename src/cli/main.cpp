// The `rarl` command. The only place that parses arguments and turns errors into exit codes:
// bad input (InputError, usage) is exit code 2 with one located message, a bug is exit code 1.
#include <CLI/CLI.hpp>

#include <iostream>

#include "cli/assembly/assembly_commands.hpp"
#include "cli/commands.hpp"
#include "cli/usage_error.hpp"
#include "util/input_error.hpp"

int main(int argc, char** argv) {
  using namespace rarl;
  CLI::App app{"rarl: robust adversarial reinforcement learning for human-robot collaborative assembly"};
  app.set_version_flag("--version", "rarl 0.1.0");
  app.require_subcommand(1);
  app.footer(
      "With no --task, every command uses the built-in workcell case study (tasks/workcell.yaml).\n"
      "Run `rarl COMMAND --help` for a command's options and examples.");
  std::vector<cli::Command> commands;
  cli::add_task_commands(app, commands);
  cli::add_rollout_command(app, commands);
  cli::add_train_command(app, commands);
  cli::add_eval_command(app, commands);
  cli::add_picture_commands(app, commands);
  cli::add_reproduce_command(app, commands);
  cli::add_assembly_commands(app, commands);  // the assembly kind's own commands
  cli::add_serve_command(app, commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << cli::usage_error(app, e, argc, argv) << "\n";
    return 2;
  }

  try {
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
    std::cerr << "error: no command given\n" << app.help();
    return 2;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\nThis is a bug in rarl; please report it.\n";
    return 1;
  }
}
