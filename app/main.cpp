// mvnplan: the command line (CONTRACT.md "The command line"). Exit status: 0 done, 3 no
// path, 2 bad input or usage with one line on stderr naming the file, the place and the problem.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "core.hpp"
#include "mvnplan/geometry/error.hpp"
#include "mvnplan/mvn/code.hpp"

int main(int argc, char** argv) {
  using namespace mvnplan;
  CLI::App cli{"mvnplan: multivalue-number path planning for non-holonomic robots (Pruski & Rohmer 1997)"};
  cli.require_subcommand(1);
  app::register_commands(cli);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    // Through InputError, which makes the message one printable line.
    std::fprintf(stderr, "mvnplan: %s\n", geometry::InputError("command line", "", e.what()).what());
    return 2;
  }
  try {
    return app::run_selected(cli);
  } catch (const geometry::InputError& e) {
    std::fprintf(stderr, "mvnplan: %s\n", app::with_flags(e).what());
    return 2;
  } catch (const mvn::MvnError& e) {
    std::fprintf(stderr, "mvnplan: internal error: %s\n", e.what());
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // e.g. `demo --out-dir` under a file: name the path and the system's reason.
    std::fprintf(stderr, "mvnplan: %s\n", geometry::InputError(e.path1().string(), "file", e.code().message()).what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "mvnplan: out of memory (see --max-memory and the grid-size cap)\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mvnplan: internal error: %s\n", e.what());
    return 1;
  }
}
