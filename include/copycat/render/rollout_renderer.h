// Rollouts drawn side by side: one tile per policy, all on the same robot and episode seeds,
// each with a caption (the policy, its episode, the return so far), by MuJoCo's own renderer
// on a headless OpenGL context (render/offscreen_gl.h). BC-OH next to FCA on one seed is the
// picture of the copycat problem.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "copycat/render/video.h"
#include "copycat/sim/env.h"

namespace copycat::render {

struct RenderOptions {
  std::vector<std::string> policies;  // checkpoints (experts or imitation policies), one tile each
  std::string robot;                  // empty: the policies' robot (they must agree)
  sim::Protocol protocol = sim::Protocol::kPaper;
  double seconds = 5.0;  // simulated time; the video plays in real time
  int fps = 30;
  uint64_t seed = 0;  // episode k of every tile is seeded MixSeed(seed, k), as in evaluate
  int tile_width = 480;
  int tile_height = 360;
  void Validate() const;
};

// What a tile shows in its caption.
struct TileStatus {
  std::string label;                     // e.g. "bc_oh  hopper_bc_oh_seed0.ckpt"
  int episode = 0;                       // 0-based, restarts when an episode ends
  int step = 0;                          // of the current episode
  double episode_return = 0;             // so far in the current episode
  std::vector<double> finished_returns;  // of the episodes that ended
};

class RolloutRenderer {
 public:
  // Loads the policies and makes the GL context; throws InvalidArgument naming a policy that
  // cannot be loaded or is for another robot, FailedPrecondition when there is no GL.
  explicit RolloutRenderer(const RenderOptions& options);
  ~RolloutRenderer();

  int frame_count() const;  // round(seconds * fps)
  int width() const;
  int height() const;
  const std::string& gl_description() const;

  // Frame k (k = 0, 1, ...) shows every tile at simulated time k / fps: the first call draws
  // the reset state, each later one first steps the tiles forward (an ended episode restarts).
  Image NextFrame();
  const std::vector<TileStatus>& tiles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace copycat::render
