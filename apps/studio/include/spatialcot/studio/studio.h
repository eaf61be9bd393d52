// The studio: a local web app (docs/studio.md) for trying tabletop tasks, house episodes and
// placement problems in a browser. The page and its JSON API are served by this class.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "spatialcot/core/status.h"

namespace spatialcot::studio {

struct StudioOptions {
  /// Address to listen on; loopback by default (the studio has no authentication).
  std::string host = "127.0.0.1";
  /// 0 picks a free port (Bind() returns it).
  int port = 8080;
  /// The folders the API may read files from (task JSON, house files, replay files). Nothing
  /// outside them is read.
  std::vector<std::string> data_dirs;
  /// Largest request body, bytes: larger bodies answer 413.
  size_t max_body_bytes = size_t{4} << 20;
  /// Episodes running at once; more answer 429.
  int max_jobs = 8;
  /// HTTP worker threads (each open event stream holds one).
  int threads = 8;
  /// Finished jobs are kept this long, and at most this many.
  double keep_finished_s = 1800.0;
  int max_finished_jobs = 64;
  /// Serve the page's files from this folder instead of the copies compiled into the binary
  /// (for working on the page without rebuilding); empty: the compiled ones.
  std::string web_root;
  /// Throws std::invalid_argument naming the bad option.
  void Validate() const;
};

class Studio {
 public:
  /// Throws std::invalid_argument on invalid options or a data folder that does not exist.
  explicit Studio(StudioOptions options);
  ~Studio();
  Studio(const Studio&) = delete;
  Studio& operator=(const Studio&) = delete;

  /// Binds the socket; returns the port. kUnavailable when it cannot bind.
  Result<int> Bind();
  /// Serves until Stop() is called (from another thread or a signal handler's thread).
  void Serve();
  /// Stops serving: cancels running jobs and waits for them.
  void Stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace spatialcot::studio
