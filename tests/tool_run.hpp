// Runs one of the project's tools as a user does, for the end-to-end suites: stdout and stderr
// captured (and stdin fed) through files in a scratch folder, the exit code returned.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "stereo/file_io.hpp"

namespace stereo::testing {

struct ToolRun {
  int code = -1;
  std::string out;
  std::string err;
};

// Runs PROGRAM ARGS in a shell, with STDIN on its standard input when given; the files it uses
// in `scratch` are removed again.
inline ToolRun RunTool(const std::string& program, const std::string& args,
                       const std::filesystem::path& scratch,
                       const std::optional<std::string>& stdin_text = std::nullopt) {
  const std::filesystem::path out = scratch / "stdout.txt", err = scratch / "stderr.txt",
                              in = scratch / "stdin.txt";
  std::string command = "'" + program + "' " + args;
  if (stdin_text) {
    std::ofstream(in) << *stdin_text;
    command += " <'" + in.string() + "'";
  }
  command += " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(command.c_str());
  ToolRun run;
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto text = [](const std::filesystem::path& file) {
    auto read = stereo::ReadTextFile(file);
    return read.has_value() ? *read : std::string();
  };
  run.out = text(out);
  run.err = text(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  if (stdin_text) std::filesystem::remove(in);
  return run;
}

}  // namespace stereo::testing
