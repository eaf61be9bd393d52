// The `spatialcot` command line.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

#include "command.h"
#include "spatialcot/core/version.h"

namespace spatialcot::apps {
std::vector<std::pair<int, RegisterFn>>& CommandRegistry() {
  static std::vector<std::pair<int, RegisterFn>> registry;
  return registry;
}
std::string& InvocationLine() {
  static std::string line;
  return line;
}
}  // namespace spatialcot::apps

int main(int argc, char** argv) {
  CLI::App app{
      "SpatialCoT: spatial reasoning planner for robots. Turns VLM rationales and image "
      "coordinates into collision-free tabletop rearrangements and navigation plans."};
  app.set_version_flag("--version", std::string("spatialcot ") + spatialcot::Version());
  app.require_subcommand(1);
  app.fallthrough(false);

  // Each module's subcommands (apps/spatialcot/cmd_<module>.cc).
  auto registry = spatialcot::apps::CommandRegistry();
  std::stable_sort(registry.begin(), registry.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [order, fn] : registry) fn(app);

  for (int i = 0; i < argc; ++i) {
    spatialcot::apps::InvocationLine() += (i ? " " : "") + std::string(i ? argv[i] : "spatialcot");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const spatialcot::apps::CommandFailed& f) {
    return f.code;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
