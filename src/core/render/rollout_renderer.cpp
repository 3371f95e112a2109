#include "copycat/render/rollout_renderer.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "copycat/common/check.h"
#include "copycat/common/rng.h"
#include "copycat/eval/evaluate.h"
#include "copycat/render/offscreen_gl.h"
#include "copycat/sim/mujoco_handle.h"

namespace copycat::render {

void RenderOptions::Validate() const {
  COPYCAT_CHECK_ARG(!policies.empty(), "render: no policy given; pass --policy once per tile");
  COPYCAT_CHECK_ARG(policies.size() <= 8, "render: ", policies.size(), " policies; at most 8 tiles");
  COPYCAT_CHECK_ARG(std::isfinite(seconds) && seconds > 0 && seconds <= 3600, "render: seconds is ", seconds,
                    "; expected 0 < seconds <= 3600");
  COPYCAT_CHECK_ARG(fps >= 1 && fps <= 240, "render: fps is ", fps, "; expected 1..240");
  COPYCAT_CHECK_ARG(tile_width >= 64 && tile_width <= 4096 && tile_width % 2 == 0, "render: tile width ",
                    tile_width, "; expected an even number in 64..4096");
  COPYCAT_CHECK_ARG(tile_height >= 64 && tile_height <= 4096 && tile_height % 2 == 0, "render: tile height ",
                    tile_height, "; expected an even number in 64..4096");
}

namespace {

std::string Label(const std::string& path, const std::string& kind) {
  const std::string method = kind == "expert/trpo" ? "expert" : kind.substr(kind.find('/') + 1);
  return method + "  " + std::filesystem::path(path).filename().string();
}

// A side view that follows the robot (gym's viewers track the torso the same way); Reacher,
// which is fixed to the table, is seen from above.
void SetCamera(const std::string& robot, mjvCamera* cam) {
  mjv_defaultCamera(cam);
  if (robot == "reacher") {
    cam->type = mjCAMERA_FREE;
    cam->lookat[0] = cam->lookat[1] = cam->lookat[2] = 0;
    cam->distance = 0.9;
    cam->elevation = -90;
    cam->azimuth = 90;
    return;
  }
  cam->type = mjCAMERA_TRACKING;
  cam->trackbodyid = 1;
  cam->distance = robot == "humanoid" || robot == "ant" ? 4.0 : 3.5;
  cam->elevation = -15;
  cam->azimuth = 90;  // looking along +y: forward (+x) runs to the right
}

// The models carry no floor texture (models/README.md), so a tracking camera would show the
// robot on a blank plane, moving or not. Distance marks every metre along x, labelled, give
// the ground something to slide past.
void AddDistanceMarks(const mjData& d, mjvScene* scene) {
  const double center = std::round(d.xpos[3]);  // body 1's x
  for (int k = -8; k <= 8 && scene->ngeom < scene->maxgeom; ++k) {
    const double x = center + k;
    mjvGeom* g = scene->geoms + scene->ngeom++;
    const mjtNum size[3] = {0.015, 1.0, 0.001};
    const mjtNum pos[3] = {x, 0, 0.001};
    const float rgba[4] = {0.25f, 0.3f, 0.25f, 1};
    mjv_initGeom(g, mjGEOM_BOX, size, pos, nullptr, rgba);
    g->category = mjCAT_DECOR;
    std::snprintf(g->label, sizeof(g->label), "%.0f m", x);
  }
}

}  // namespace

struct RolloutRenderer::Impl {
  struct Tile {
    std::unique_ptr<sim::Env> env;
    std::unique_ptr<sim::Actor> actor;
    mjvScene scene;
    mjvCamera camera;
    TileStatus status;
    int64_t steps_total = 0;  // over all episodes: the tile's clock in steps
  };

  RenderOptions options;
  OffscreenGl gl;
  sim::UniqueMjModel render_model;  // a copy with the offscreen buffer sized to the frame
  mjrContext context;
  mjvOption vis;
  std::vector<Tile> tiles;
  std::vector<TileStatus> statuses;
  std::vector<double> action;
  std::vector<uint8_t> flipped;
  int frame = 0;
  int width = 0, height = 0;

  explicit Impl(const RenderOptions& o) : options(o) {
    options.Validate();
    std::vector<std::string> kinds(options.policies.size());
    for (size_t i = 0; i < options.policies.size(); ++i) {
      const std::string robot = eval::CheckpointRobot(options.policies[i], &kinds[i]);
      if (options.robot.empty()) options.robot = robot;
      COPYCAT_CHECK_ARG(robot == options.robot, "render: policy '", options.policies[i], "' is for ", robot,
                        ", not ", options.robot, "; every tile shows the same robot");
    }
    sim::EnvOptions env_options;
    env_options.robot = options.robot;
    env_options.protocol = options.protocol;
    env_options.clip_actions = true;  // as evaluate
    const sim::SharedMjModel model = sim::LoadEnvModel(env_options);
    width = options.tile_width * static_cast<int>(options.policies.size());
    height = options.tile_height;
    render_model.reset(mj_copyModel(nullptr, model.get()));
    render_model->vis.global.offwidth = std::max(render_model->vis.global.offwidth, width);
    render_model->vis.global.offheight = std::max(render_model->vis.global.offheight, height);
    mjv_defaultOption(&vis);
    mjr_defaultContext(&context);
    // Captions at a size the tile can carry beside the robot.
    mjr_makeContext(render_model.get(), &context,
                    options.tile_height < 300 ? mjFONTSCALE_100 : mjFONTSCALE_150);
    mjr_setBuffer(mjFB_OFFSCREEN, &context);
    if (context.currentBuffer != mjFB_OFFSCREEN) {
      mjr_freeContext(&context);
      throw FailedPrecondition(
          StrCat("render: the offscreen framebuffer is not supported by ", gl.description()));
    }
    tiles.resize(options.policies.size());
    for (size_t i = 0; i < tiles.size(); ++i) {
      Tile& t = tiles[i];
      t.env = std::make_unique<sim::Env>(env_options, model);
      t.actor = eval::MakeActor(options.policies[i]);
      t.status.label = Label(options.policies[i], kinds[i]);
      mjv_defaultScene(&t.scene);
      mjv_makeScene(render_model.get(), &t.scene, 2000);
      SetCamera(options.robot, &t.camera);
      StartEpisode(t);
    }
    action.resize(tiles[0].env->action_dim());
  }

  ~Impl() {
    for (Tile& t : tiles) mjv_freeScene(&t.scene);
    mjr_freeContext(&context);
  }

  void StartEpisode(Tile& t) {
    t.env->Reset(MixSeed(options.seed, static_cast<uint64_t>(t.status.episode)));
    t.actor->BeginEpisode(*t.env);
    t.status.step = 0;
    t.status.episode_return = 0;
  }

  // Steps a tile until its clock reaches `time_s`.
  void Advance(Tile& t, double time_s) {
    const double dt = t.env->timing().dt_s;
    while (static_cast<double>(t.steps_total + 1) * dt <= time_s + 1e-9) {
      t.actor->Act(*t.env, action.data());
      const sim::StepResult r = t.env->Step(action);
      ++t.steps_total;
      ++t.status.step;
      t.status.episode_return += r.reward;
      if (r.done()) {
        t.status.finished_returns.push_back(t.status.episode_return);
        ++t.status.episode;
        StartEpisode(t);
      }
    }
  }

  void Draw(Tile& t, int index) {
    const mjrRect viewport = {index * options.tile_width, 0, options.tile_width, options.tile_height};
    mjv_updateScene(render_model.get(), t.env->mutable_data(), &vis, nullptr, &t.camera, mjCAT_ALL, &t.scene);
    if (options.robot != "reacher") AddDistanceMarks(*t.env->data(), &t.scene);
    mjr_render(viewport, &t.scene, &context);
    const double time_s = t.status.step * t.env->timing().dt_s;
    std::string content =
        StrCat(t.status.episode + 1, "\n", Fixed(time_s, 2), " s\n", Fixed(t.status.episode_return, 1));
    std::string titles = "episode\ntime\nreturn";
    if (!t.status.finished_returns.empty()) {
      titles += "\nlast episode";
      content += "\n" + Fixed(t.status.finished_returns.back(), 1);
    }
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, t.status.label.c_str(), nullptr, &context);
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, titles.c_str(), content.c_str(), &context);
  }

  static std::string Fixed(double x, int digits) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.*f", digits, x);
    return buf;
  }

  Image Next() {
    const double time_s = static_cast<double>(frame) / options.fps;
    for (size_t i = 0; i < tiles.size(); ++i) {
      Advance(tiles[i], time_s);
      Draw(tiles[i], static_cast<int>(i));
    }
    ++frame;
    Image image;
    image.width = width;
    image.height = height;
    const size_t row = 3 * static_cast<size_t>(width);
    flipped.resize(row * height);
    mjr_readPixels(flipped.data(), nullptr, {0, 0, width, height}, &context);
    image.rgb.resize(row * height);
    for (int y = 0; y < height; ++y) {  // OpenGL's rows run bottom to top
      std::copy_n(flipped.data() + (height - 1 - y) * row, row, image.rgb.data() + y * row);
    }
    statuses.clear();
    for (const Tile& t : tiles) statuses.push_back(t.status);
    return image;
  }
};

RolloutRenderer::RolloutRenderer(const RenderOptions& options) : impl_(std::make_unique<Impl>(options)) {}
RolloutRenderer::~RolloutRenderer() = default;
int RolloutRenderer::frame_count() const {
  return static_cast<int>(std::lround(impl_->options.seconds * impl_->options.fps));
}
int RolloutRenderer::width() const { return impl_->width; }
int RolloutRenderer::height() const { return impl_->height; }
const std::string& RolloutRenderer::gl_description() const { return impl_->gl.description(); }
Image RolloutRenderer::NextFrame() { return impl_->Next(); }
const std::vector<TileStatus>& RolloutRenderer::tiles() const { return impl_->statuses; }

}  // namespace copycat::render
