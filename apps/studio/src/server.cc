// The HTTP layer of the studio: routes to the API handlers, the event streams, the page's files,
// request limits and errors as JSON. The only file that includes cpp-httplib.
// clang-format off
#include <Eigen/Core>  // before httplib.h: resolv.h's _res macro breaks Eigen
#include <httplib.h>
// clang-format on

#include <atomic>
#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "api.h"
#include "assets.h"
#include "spatialcot/core/version.h"
#include "spatialcot/planner/perception.h"
#include "spatialcot/sim/generator.h"
#include "spatialcot/studio/studio.h"

namespace spatialcot::studio {

void StudioOptions::Validate() const {
  if (port < 0 || port > 65535) throw std::invalid_argument("studio: --port must be in 0..65535");
  if (host.empty()) throw std::invalid_argument("studio: --host is empty");
  if (max_body_bytes < 1024)
    throw std::invalid_argument("studio: --max-body must be >= 1024 bytes");
  if (max_jobs < 1) throw std::invalid_argument("studio: --max-jobs must be >= 1");
  if (threads < 2) throw std::invalid_argument("studio: --threads must be >= 2");
  if (!(keep_finished_s >= 0.0) || max_finished_jobs < 1) {
    throw std::invalid_argument("studio: finished jobs must be kept (>= 0 s, >= 1 job)");
  }
}

Reply Info(const ApiContext& ctx) {
  Json families = Json::array();
  for (const std::string& f : sim::TaskFamilies()) {
    Json levels = Json::array();
    for (int level = 1; level <= 4; ++level) {
      for (const std::string& g : sim::FamiliesAtLevel(level)) {
        if (g == f) levels.push_back(level);
      }
    }
    families.push_back({{"family", f}, {"levels", levels}});
  }
  Json data = Json::array();
  for (const auto& root : ctx.folders.roots()) data.push_back(root.string());
  return Reply::Ok(
      Json{{"version", Version()},
           {"families", families},
           {"reasoners", {"heuristic", "openai", "replay"}},
           {"solvers", {"auto", "fast", "ceres", "ipopt"}},
           {"perceptions", planner::PerceptionNames()},
           {"data", data},
           {"limits",
            {{"max_body_bytes", ctx.options.max_body_bytes}, {"max_jobs", ctx.options.max_jobs}}}});
}

Reply ListFiles(const ApiContext& ctx, const std::string& ending) {
  if (ending != ".json" && ending != ".jsonl" && ending != ".jsonl.gz") {
    return Reply::Error(400, "invalid_argument", "ext must be .json, .jsonl or .jsonl.gz");
  }
  Json files = Json::array();
  for (const auto& [path, bytes] : ctx.folders.List(ending, 500)) {
    files.push_back({{"path", path.string()}, {"bytes", bytes}});
  }
  return Reply::Ok(Json{{"files", files}});
}

Reply JobStatus(const ApiContext& ctx, const std::string& id) {
  const std::shared_ptr<Job> job = ctx.jobs.Find(id);
  if (!job) return Reply::Error(404, "not_found", "no job " + id);
  return Reply::Ok(Json{{"job", job->id()},
                        {"kind", job->kind()},
                        {"state", JobStateName(job->state())},
                        {"events", job->event_count()}});
}

Reply JobControl(const ApiContext& ctx, const std::string& id, const Json& body) {
  const std::shared_ptr<Job> job = ctx.jobs.Find(id);
  if (!job) return Reply::Error(404, "not_found", "no job " + id);
  if (!body.is_object()) return Reply::Error(400, "invalid_argument", "expected a JSON object");
  STUDIO_ASSIGN_OR_REPLY(const std::string action, StringField(body, "action", ""));
  std::optional<Vector2> point;
  if (body.contains("point")) {
    const Json& p = body.at("point");
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
      return Reply::Error(400, "invalid_argument", "field 'point': expected [x, y]");
    }
    point = Vector2(p[0].get<double>(), p[1].get<double>());
    if (!(point->x() >= 0.0 && point->x() <= 1.0 && point->y() >= 0.0 && point->y() <= 1.0)) {
      return Reply::Error(400, "invalid_argument", "field 'point': x and y must be in [0, 1]");
    }
  }
  return job->Control(action, point);
}

Reply JobCancel(const ApiContext& ctx, const std::string& id) {
  const std::shared_ptr<Job> job = ctx.jobs.Find(id);
  if (!job) return Reply::Error(404, "not_found", "no job " + id);
  job->Cancel();
  return Reply::Ok(Json{{"ok", true}});
}

namespace {

std::string MimeOf(const std::string& name) {
  auto ends = [&](const char* e) {
    const std::string s(e);
    return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  return "application/octet-stream";
}

void Send(httplib::Response& res, const Reply& reply) {
  res.status = reply.status;
  res.set_content(reply.body.dump(-1, ' ', false, Json::error_handler_t::replace),
                  "application/json");
}

}  // namespace

struct Studio::Impl {
  explicit Impl(StudioOptions o)
      : options(std::move(o)),
        folders(options.data_dirs),
        jobs(options.max_jobs, options.keep_finished_s, options.max_finished_jobs),
        ctx{options, folders, jobs, houses} {}

  StudioOptions options;
  DataFolders folders;
  JobRegistry jobs;
  HouseCache houses;
  ApiContext ctx;
  httplib::Server server;
  std::atomic<bool> stopping{false};

  // A handler of a JSON body: malformed JSON is a 400 before the handler runs.
  using BodyHandler = Reply (*)(const ApiContext&, const Json&);
  void Post(const std::string& pattern, BodyHandler handler) {
    server.Post(pattern, [this, handler](const httplib::Request& req, httplib::Response& res) {
      Json body;
      if (Reply parsed = ParseBody(req.body, &body); !parsed.ok()) {
        Send(res, parsed);
        return;
      }
      Send(res, handler(ctx, body));
    });
  }

  void ServeFile(const std::string& name, httplib::Response& res) {
    if (!options.web_root.empty()) {
      if (name.find("..") != std::string::npos) {
        Send(res, Reply::Error(404, "not_found", "no file " + name));
        return;
      }
      std::ifstream in(std::filesystem::path(options.web_root) / name, std::ios::binary);
      if (in) {
        std::ostringstream s;
        s << in.rdbuf();
        res.set_header("Cache-Control", "no-store");
        res.set_content(s.str(), MimeOf(name));
        return;
      }
    } else {
      for (const EmbeddedFile& f : EmbeddedFiles()) {
        if (name != f.name) continue;
        res.set_header("Cache-Control", "no-cache");
        res.set_content(reinterpret_cast<const char*>(f.data), f.size, MimeOf(name));
        return;
      }
    }
    Send(res, Reply::Error(404, "not_found", "no file " + name));
  }

  void Events(const std::string& id, httplib::Response& res) {
    std::shared_ptr<Job> job = jobs.Find(id);
    if (!job) {
      Send(res, Reply::Error(404, "not_found", "no job " + id));
      return;
    }
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Accel-Buffering", "no");
    auto next = std::make_shared<size_t>(0);
    res.set_chunked_content_provider(
        "text/event-stream", [this, job, next](size_t, httplib::DataSink& sink) {
          std::vector<JobEvent> events;
          const bool more = job->ReadEvents(*next, &events, std::chrono::milliseconds(1000));
          if (stopping) return false;
          if (events.empty()) {
            if (!more) {
              sink.done();
              return true;
            }
            static const std::string kKeepAlive = ": keep-alive\n\n";
            return sink.write(kKeepAlive.data(), kKeepAlive.size());
          }
          for (const JobEvent& e : events) {
            const std::string frame = "event: " + e.name + "\ndata: " + e.data + "\n\n";
            if (!sink.write(frame.data(), frame.size())) return false;
            ++*next;
          }
          return true;
        });
  }

  void Routes() {
    server.set_payload_max_length(options.max_body_bytes);
    server.new_task_queue = [this] {
      return new httplib::ThreadPool(static_cast<size_t>(options.threads));
    };
    server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
      if (!res.body.empty()) return;
      std::string message = res.status == 404   ? "no such route"
                            : res.status == 413 ? "the request body is over the studio's --max-body"
                                                : "the request was refused";
      Send(res, Reply::Error(res.status, ErrorCodeOfHttpStatus(res.status), message));
    });
    server.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
          std::string what = "unknown error";
          try {
            std::rethrow_exception(ep);
          } catch (const std::exception& e) {
            what = e.what();
          } catch (...) {
          }
          Send(res, Reply::Error(500, "internal", what));
        });

    server.Get("/", [this](const httplib::Request&, httplib::Response& res) {
      ServeFile("index.html", res);
    });
    server.Get(R"(/([A-Za-z0-9_\-]+\.(html|js|css)))",
               [this](const httplib::Request& req, httplib::Response& res) {
                 ServeFile(req.matches[1], res);
               });

    server.Get("/api/info",
               [this](const httplib::Request&, httplib::Response& res) { Send(res, Info(ctx)); });
    server.Get("/api/files", [this](const httplib::Request& req, httplib::Response& res) {
      Send(res, ListFiles(ctx, req.has_param("ext") ? req.get_param_value("ext") : ".json"));
    });
    Post("/api/table/task", &TableTask);
    Post("/api/table/observe", &TableObserve);
    Post("/api/table/run", &TableRun);
    Post("/api/house/list", &HouseList);
    Post("/api/house/episodes", &HouseEpisodes);
    Post("/api/house/map", &HouseMapImage);
    Post("/api/house/run", &HouseRun);
    Post("/api/solvers/example", &SolversExample);
    Post("/api/solvers/refine", &SolversRefine);

    const std::string job = R"(/api/jobs/([A-Za-z0-9]+))";
    server.Get(job, [this](const httplib::Request& req, httplib::Response& res) {
      Send(res, JobStatus(ctx, req.matches[1]));
    });
    server.Get(job + "/events", [this](const httplib::Request& req, httplib::Response& res) {
      Events(req.matches[1], res);
    });
    server.Post(job + "/control", [this](const httplib::Request& req, httplib::Response& res) {
      Json body;
      if (Reply parsed = ParseBody(req.body, &body); !parsed.ok()) {
        Send(res, parsed);
        return;
      }
      Send(res, JobControl(ctx, req.matches[1], body));
    });
    server.Post(job + "/cancel", [this](const httplib::Request& req, httplib::Response& res) {
      Send(res, JobCancel(ctx, req.matches[1]));
    });
    server.Delete(job, [this](const httplib::Request& req, httplib::Response& res) {
      Send(res, JobCancel(ctx, req.matches[1]));
    });
  }
};

namespace {

StudioOptions Validated(StudioOptions o) {
  o.Validate();
  return o;
}

}  // namespace

Studio::Studio(StudioOptions options)
    : impl_(std::make_unique<Impl>(Validated(std::move(options)))) {
  impl_->Routes();
}

Studio::~Studio() { Stop(); }

Result<int> Studio::Bind() {
  const int port = impl_->options.port == 0
                       ? impl_->server.bind_to_any_port(impl_->options.host)
                       : (impl_->server.bind_to_port(impl_->options.host, impl_->options.port)
                              ? impl_->options.port
                              : -1);
  if (port < 0) {
    return UnavailableError("studio: cannot listen on " + impl_->options.host + ":" +
                            std::to_string(impl_->options.port) + " (in use, or no such address)");
  }
  return port;
}

void Studio::Serve() { impl_->server.listen_after_bind(); }

void Studio::Stop() {
  if (!impl_) return;
  impl_->stopping = true;
  impl_->jobs.Shutdown();
  impl_->server.stop();
}

}  // namespace spatialcot::studio
