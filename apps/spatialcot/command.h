// Shared plumbing for the `spatialcot` subcommands. Each module's commands live in their own
// cmd_<module>.cc and register themselves through a Register*Commands function called by main.cc.
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "spatialcot/core/status.h"

namespace spatialcot::apps {

/// Thrown by a subcommand callback after it has printed its error; main() exits with `code`.
struct CommandFailed {
  int code = 1;
};

/// Prints "error: <message>" to stderr and fails the command with `code`.
[[noreturn]] inline void Fail(const Status& status, int code = 1) {
  std::cerr << "error: " << status.message() << "\n";
  throw CommandFailed{code};
}

/// Returns the value of an OK result, or fails the command with its message.
template <typename T>
T ValueOrFail(Result<T> result, int code = 1) {
  if (!result.ok()) Fail(result.status(), code);
  return std::move(result).value();
}

inline void OkOrFail(const Status& status, int code = 1) {
  if (!status.ok()) Fail(status, code);
}

/// The command line as typed (set by main before parsing), for reports.
std::string& InvocationLine();

/// Adds one module's subcommands to the app.
using RegisterFn = void (*)(CLI::App& app);

/// The registered modules' functions, in `order` (lower first; used for --help listing order).
std::vector<std::pair<int, RegisterFn>>& CommandRegistry();

struct CommandRegistrar {
  CommandRegistrar(int order, RegisterFn fn) { CommandRegistry().emplace_back(order, fn); }
};

/// In cmd_<module>.cc: SPATIALCOT_REGISTER_COMMANDS(30, RegisterSolverCommands);
#define SPATIALCOT_REGISTER_COMMANDS(order, fn) \
  static const ::spatialcot::apps::CommandRegistrar spatialcot_registrar_##fn(order, fn)

}  // namespace spatialcot::apps
