/// triprtd_config: writes a config derived from one of the project's with some values replaced
/// (README.md). Exit status: 0 written, 2 bad input (the file, key or value is named).
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "triprtd/common/file_io.h"
#include "triprtd/config/config_node.h"

int main(int argc, char** argv) {
  CLI::App app{"TRIP-RTD config: derive a config file from the project's, values replaced"};
  app.require_subcommand(1);
  CLI::App* derive = app.add_subcommand(
      "derive", "BASE with each --set key.path=value applied (the key must exist), to --out");
  std::string base, out;
  std::vector<std::string> sets;
  derive->add_option("base", base, "The config to start from, e.g. deploy/config/offline.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  derive->add_option("--set", sets, "key.path=value (value in YAML), e.g. targetsets.grid=9")
      ->required();
  derive->add_option("--out", out, "The derived file")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);
    std::fprintf(stderr, "triprtd_config: %s (see --help)\n", error.what());
    return 2;
  }
  triprtd::Result<std::string> text = triprtd::config::DeriveConfigText(base, sets);
  if (!text) {
    std::fprintf(stderr, "triprtd_config: %s\n", text.error().message.c_str());
    return 2;
  }
  if (triprtd::Result<void> wrote = triprtd::WriteFileAtomically(out, *text); !wrote) {
    std::fprintf(stderr, "triprtd_config: %s\n", wrote.error().message.c_str());
    return 2;
  }
  return 0;
}
