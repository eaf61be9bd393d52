// The studio's API handlers (docs/studio.md): each takes the request's JSON body and answers a
// Reply. The HTTP layer (server.cc) routes to them; tests call them directly too.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "files.h"
#include "jobs.h"
#include "reply.h"
#include "spatialcot/studio/studio.h"

namespace spatialcot::planner {
struct NavWorld;
}
namespace spatialcot::sim {
struct House;
}

namespace spatialcot::studio {

/// House files read once, and houses built once per (file, index), shared read-only by the jobs
/// that use them.
class HouseCache {
 public:
  /// The houses of `file` (a canonical path), read on first use.
  Result<std::shared_ptr<const std::vector<sim::House>>> Houses(const std::filesystem::path& file);
  /// The world of house `index` of `file` (a canonical path): built on first use.
  Result<std::shared_ptr<const planner::NavWorld>> Get(const std::filesystem::path& file,
                                                       int index);

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const std::vector<sim::House>>> files_;
  static constexpr size_t kMaxWorlds = 16;
  std::map<std::pair<std::string, int>, std::shared_ptr<const planner::NavWorld>> worlds_;
  std::vector<std::pair<std::string, int>> order_;
};

struct ApiContext {
  const StudioOptions& options;
  const DataFolders& folders;
  JobRegistry& jobs;
  HouseCache& houses;
};

Reply Info(const ApiContext& ctx);
Reply ListFiles(const ApiContext& ctx, const std::string& ending);

Reply TableTask(const ApiContext& ctx, const Json& body);
Reply TableObserve(const ApiContext& ctx, const Json& body);
Reply TableRun(const ApiContext& ctx, const Json& body);

Reply HouseList(const ApiContext& ctx, const Json& body);
Reply HouseEpisodes(const ApiContext& ctx, const Json& body);
Reply HouseMapImage(const ApiContext& ctx, const Json& body);
Reply HouseRun(const ApiContext& ctx, const Json& body);

Reply SolversExample(const ApiContext& ctx, const Json& body);
Reply SolversRefine(const ApiContext& ctx, const Json& body);

Reply JobStatus(const ApiContext& ctx, const std::string& id);
Reply JobControl(const ApiContext& ctx, const std::string& id, const Json& body);
Reply JobCancel(const ApiContext& ctx, const std::string& id);

}  // namespace spatialcot::studio
