// What every command-line tool shares: CLI11 parsing that turns bad arguments into one line on
// stderr and exit code 2, and the exit codes themselves.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

namespace tools {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // something went wrong that is not the input's fault
inline constexpr int kExitBadInput = 2;  // bad arguments or bad input files

// Prints "TOOL: MESSAGE" on stderr and returns kExitBadInput.
inline int BadInput(const std::string& tool, const std::string& message) {
  std::fprintf(stderr, "%s: %s\n", tool.c_str(), message.c_str());
  return kExitBadInput;
}

// Parses argv; returns -1 to go on, or the exit code to return now (0 after --help).
inline int Parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return BadInput(app.get_name(), std::string(e.what()) + " (see --help)");
  }
  return -1;
}

}  // namespace tools
