// `spatialcot studio`: the local web app (docs/studio.md).
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "command.h"
#include "spatialcot/studio/studio.h"

namespace spatialcot::apps {
namespace {

studio::Studio* g_studio = nullptr;

void OnSignal(int) {
  // Stop from another thread: Stop() joins the jobs, which must not happen in the handler.
  if (g_studio != nullptr) std::thread([] { g_studio->Stop(); }).detach();
}

// The default data folders: $SPATIALCOT_DATA and the repository's data/ (found from the
// binary's folder, build/bin, or the working folder).
std::vector<std::string> DefaultDataFolders() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("SPATIALCOT_DATA"); env != nullptr && *env != '\0') {
    if (std::filesystem::is_directory(env)) dirs.push_back(env);
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  for (const std::filesystem::path& base :
       {ec ? std::filesystem::path() : exe.parent_path().parent_path().parent_path(),
        std::filesystem::current_path(ec)}) {
    if (base.empty()) continue;
    if (std::filesystem::is_directory(base / "data" / "houses")) {
      dirs.push_back((base / "data").string());
      break;
    }
  }
  return dirs;
}

void RegisterStudioCommands(CLI::App& app) {
  auto options = std::make_shared<studio::StudioOptions>();
  CLI::App* cmd = app.add_subcommand(
      "studio", "Serve the studio: try tasks, houses and solvers in a browser (docs/studio.md)");
  cmd->add_option("--host", options->host, "Address to listen on")->capture_default_str();
  cmd->add_option("--port", options->port, "Port (0: a free one, printed)")->capture_default_str();
  cmd->add_option("--data", options->data_dirs,
                  "A folder the API may read files from (repeatable; default $SPATIALCOT_DATA and "
                  "the repository's data/)");
  cmd->add_option("--max-body", options->max_body_bytes, "Largest request body, bytes")
      ->capture_default_str();
  cmd->add_option("--max-jobs", options->max_jobs, "Episodes running at once")->capture_default_str();
  cmd->add_option("--threads", options->threads, "HTTP worker threads")->capture_default_str();
  cmd->add_option("--web-root", options->web_root,
                  "Serve the page's files from this folder (working on the page) instead of the "
                  "compiled-in copies");
  cmd->callback([options] {
    studio::StudioOptions o = *options;
    if (o.data_dirs.empty()) o.data_dirs = DefaultDataFolders();
    std::unique_ptr<studio::Studio> s;
    try {
      s = std::make_unique<studio::Studio>(o);
    } catch (const std::invalid_argument& e) {
      Fail(InvalidArgumentError(e.what()), 2);
    }
    const int port = ValueOrFail(s->Bind());
    std::cout << "studio: http://" << o.host << ":" << port << "/" << std::endl;
    for (const std::string& d : o.data_dirs) std::cout << "  data: " << d << "\n";
    std::cout << "  Ctrl-C stops it." << std::endl;
    g_studio = s.get();
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    s->Serve();
    s->Stop();
    g_studio = nullptr;
  });
}

SPATIALCOT_REGISTER_COMMANDS(90, RegisterStudioCommands);

}  // namespace
}  // namespace spatialcot::apps
