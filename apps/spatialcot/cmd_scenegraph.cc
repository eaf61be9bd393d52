// `spatialcot scenegraph CLOUD [--json OUT] [--png OUT] [--units m|mm|auto] [--segment-by-labels]
// [--score]`: builds the scene graph of a PCD/PLY cloud (docs/scenegraph.md).
#include <iostream>
#include <memory>
#include <string>

#include "command.h"
#include "spatialcot/core/io.h"
#include "spatialcot/scenegraph/scenegraph.h"

namespace spatialcot::apps {
namespace {

struct ScenegraphArgs {
  std::string cloud;
  std::string json_out;
  std::string png_out;
  std::string units = "auto";
  bool segment_by_labels = false;
  bool score = false;
  bool quiet = false;
};

void RunScenegraph(const ScenegraphArgs& a) {
  namespace sg = spatialcot::scenegraph;
  sg::LoadOptions load;
  load.units = ValueOrFail(sg::ParseLengthUnits(a.units), 2);
  const PointCloud cloud = ValueOrFail(sg::LoadPointCloud(a.cloud, load));
  sg::BuilderOptions options;
  options.segment_by_labels = a.segment_by_labels;
  options.assign_points_unorganized = a.score;
  sg::BuildSummary summary;
  const SceneGraph graph = ValueOrFail(sg::BuildSceneGraph(cloud, options, &summary));
  if (!a.quiet) {
    std::cout << summary.BriefReport() << "\n";
    for (const auto& o : graph.objects) {
      std::cout << "  object " << o.id << ": " << o.n_points << " points, centroid ["
                << o.centroid_F.x() << ", " << o.centroid_F.y() << ", " << o.centroid_F.z()
                << "] m, footprint " << o.footprint_size_m.x() << " x " << o.footprint_size_m.y()
                << " m, top " << o.height_m << " m, on "
                << (o.on ? std::to_string(*o.on) : std::string("support")) << "\n";
    }
  }
  if (a.score) {
    const auto score = ValueOrFail(sg::ScoreAgainstLabels(graph, cloud));
    std::cout << "score: " << score.Report() << "\n";
  }
  if (!a.json_out.empty()) OkOrFail(WriteJsonFile(a.json_out, ToJson(graph)));
  if (!a.png_out.empty()) {
    const ImageRgb8 image = ValueOrFail(sg::RenderSceneGraph(graph, cloud));
    OkOrFail(WritePng(a.png_out, image));
  }
}

void RegisterScenegraphCommands(CLI::App& app) {
  auto args = std::make_shared<ScenegraphArgs>();
  CLI::App* cmd = app.add_subcommand(
      "scenegraph", "Build the scene graph (support plane, objects, relations) of a PCD/PLY cloud");
  cmd->add_option("cloud", args->cloud, "Point cloud file (.pcd or .ply)")->required();
  cmd->add_option("--json", args->json_out, "Write the scene graph JSON here");
  cmd->add_option("--png", args->png_out, "Write an overlay image of objects and relations here");
  cmd->add_option("--units", args->units, "Length unit of the file: m, mm or auto (default auto)")
      ->check(CLI::IsMember({"m", "mm", "auto"}));
  cmd->add_flag("--segment-by-labels", args->segment_by_labels,
                "Segment by the cloud's instance labels (oracle perception)");
  cmd->add_flag("--score", args->score,
                "Score the segmentation against the cloud's labels (mOSD convention)");
  cmd->add_flag("--quiet", args->quiet, "Do not print the summary");
  cmd->callback([args] { RunScenegraph(*args); });
}

}  // namespace

SPATIALCOT_REGISTER_COMMANDS(40, RegisterScenegraphCommands);

}  // namespace spatialcot::apps
