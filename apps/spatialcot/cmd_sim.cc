// `spatialcot tabletop ...`: generate tasks, render observations, check goals (docs/sim.md).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "command.h"
#include "spatialcot/core/io.h"
#include "spatialcot/sim/generator.h"
#include "spatialcot/sim/overlay.h"
#include "spatialcot/sim/predicates.h"
#include "spatialcot/sim/render.h"
#include "spatialcot/sim/task_io.h"

namespace spatialcot::apps {
namespace {

constexpr int kBadInput = 2;

struct GenerateArgs {
  int level = 1;
  uint64_t seed = 0;
  std::string family;
  std::string out;
};

struct RenderArgs {
  std::string task;
  std::string out;
  std::string depth;
  std::string cloud;
  std::string label_png;
  std::string view = "oblique";
  std::string layout = "initial";
  uint64_t seed = 0;
  bool labels = false;
  bool no_noise = false;
  int width = 640;
  int height = 480;
};

struct CheckArgs {
  std::string task;
  std::string layout = "initial";
};

const TabletopScene& SelectLayout(const TabletopTask& task, const std::string& layout) {
  if (layout == "initial") return task.scene;
  if (layout == "reference") {
    if (!task.reference_layout)
      Fail(InvalidArgumentError("the task has no reference_layout"), kBadInput);
    return *task.reference_layout;
  }
  Fail(InvalidArgumentError("--layout must be 'initial' or 'reference', got '" + layout + "'"),
       kBadInput);
}

void RunGenerate(const GenerateArgs& a) {
  sim::GeneratorOptions o;
  o.level = a.level;
  o.seed = a.seed;
  o.family = a.family;
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    Fail(InvalidArgumentError(e.what()), kBadInput);
  }
  const TabletopTask task = ValueOrFail(sim::GenerateTask(o));
  OkOrFail(sim::WriteTaskFile(a.out, task));
  std::cout << "wrote " << a.out << ": " << task.id << ", " << task.scene.objects.size()
            << " objects, step limit " << task.step_limit << "\n"
            << task.instruction << "\n";
}

void RunRender(const RenderArgs& a) {
  const TabletopTask task = ValueOrFail(sim::ReadTaskFile(a.task), kBadInput);
  const TabletopScene& scene = SelectLayout(task, a.layout);
  const sim::CameraView view = ValueOrFail(sim::ParseCameraView(a.view), kBadInput);
  if (a.width < 16 || a.height < 16)
    Fail(InvalidArgumentError("--width/--height must be at least 16"), kBadInput);
  sim::RenderOptions ro;
  ro.seed = a.seed;
  ro.depth_noise = !a.no_noise;
  const PinholeCamera camera = sim::TabletopCamera(scene, view, a.width, a.height);
  const sim::Observation obs = sim::Render(scene, camera, ro);
  ImageRgb8 image = obs.rgb;
  if (a.labels) {
    sim::Overlay overlay(image);
    for (const auto& o : scene.objects) {
      const double top = scene.BaseHeight(o.id) + o.height_m();
      const auto xy = camera.ProjectToNormalized(Vector3(o.pose.x, o.pose.y, top));
      if (xy.ok()) overlay.Point(*xy, {255, 255, 255}, o.id);
    }
    overlay.Title(task.instruction);
    image = overlay.Finish();
  }
  // Everything is computed before anything is written; writers are atomic.
  OkOrFail(WritePng(a.out, image));
  std::cout << "wrote " << a.out << " (" << a.width << "x" << a.height << ", " << a.view << ")\n";
  if (!a.depth.empty()) {
    OkOrFail(WriteDepthPng(a.depth, obs.depth));
    std::cout << "wrote " << a.depth << " (16-bit depth, mm)\n";
  }
  if (!a.label_png.empty()) {
    OkOrFail(WritePng(a.label_png, sim::LabelImage(obs)));
    std::cout << "wrote " << a.label_png << " (instance labels, black = table/background)\n";
  }
  if (!a.cloud.empty()) {
    OkOrFail(WritePcd(a.cloud, obs.cloud));
    std::cout << "wrote " << a.cloud << " (organized, camera frame, labels)\n";
  }
}

void RunCheck(const CheckArgs& a) {
  const TabletopTask task = ValueOrFail(sim::ReadTaskFile(a.task), kBadInput);
  const TabletopScene& scene = SelectLayout(task, a.layout);
  const sim::GoalCheck check = sim::CheckGoal(task.goal, scene);
  std::cout << task.instruction << "\n" << check.Summary();
  if (!check.holds) throw CommandFailed{1};
}

void RegisterSimCommands(CLI::App& app) {
  CLI::App* tt = app.add_subcommand("tabletop", "Tabletop world: generate, render, check tasks");
  tt->require_subcommand(1);

  auto g = std::make_shared<GenerateArgs>();
  CLI::App* gen = tt->add_subcommand("generate", "Generate a seeded task (docs/tasks.md levels)");
  gen->add_option("--level", g->level, "Level 1..4 (the paper's Table 2)")
      ->required()
      ->check(CLI::Range(1, 4));
  gen->add_option("--seed", g->seed, "Seed")->required();
  gen->add_option("--family", g->family, "Instruction family (default: drawn)");
  gen->add_option("--out", g->out, "Output task JSON")->required();
  gen->callback([g] { RunGenerate(*g); });

  auto r = std::make_shared<RenderArgs>();
  CLI::App* ren = tt->add_subcommand("render", "Render a task's scene: RGB, depth, point cloud");
  ren->add_option("task", r->task, "Task JSON")->required();
  ren->add_option("--out", r->out, "Output RGB PNG")->required();
  ren->add_option("--depth", r->depth, "Output 16-bit depth PNG (mm)");
  ren->add_option("--cloud", r->cloud, "Output organized PCD (camera frame, labels)");
  ren->add_option("--label-png", r->label_png, "Output instance-label PNG (exact labels)");
  ren->add_option("--view", r->view, "oblique (default) or top");
  ren->add_option("--layout", r->layout, "initial (default) or reference");
  ren->add_option("--seed", r->seed, "Depth noise seed");
  ren->add_flag("--labels", r->labels, "Draw object ids and the instruction on the image");
  ren->add_flag("--no-noise", r->no_noise, "Exact depth");
  ren->add_option("--width", r->width, "Image width (px)");
  ren->add_option("--height", r->height, "Image height (px)");
  ren->callback([r] { RunRender(*r); });

  auto c = std::make_shared<CheckArgs>();
  CLI::App* chk = tt->add_subcommand(
      "check", "Print which goal predicates hold (exit 0 holds, 1 not, 2 bad input)");
  chk->add_option("task", c->task, "Task JSON")->required();
  chk->add_option("--layout", c->layout, "initial (default) or reference");
  chk->callback([c] { RunCheck(*c); });
}

}  // namespace

SPATIALCOT_REGISTER_COMMANDS(20, RegisterSimCommands);

}  // namespace spatialcot::apps
