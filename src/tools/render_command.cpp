// `copycat render`: rollouts of one or more policies as a tiled MP4 (or PNG frames).
#include <filesystem>
#include <iostream>

#include "cli_args.h"
#include "commands.h"
#include "copycat/common/check.h"
#include "copycat/common/paths.h"
#include "copycat/common/progress.h"
#include "copycat/render/rollout_renderer.h"

namespace copycat::cli {

int RunRender(const std::vector<std::string>& argv) {
  Args args(
      "render",
      "Renders rollouts of one or more policies side by side, one tile each with a caption\n"
      "(the policy, its episode, the return so far), all on the same robot and episode seeds\n"
      "(episode k seeded MixSeed(seed, k), as `copycat evaluate`; an episode that ends restarts\n"
      "with the next). MuJoCo's renderer runs on a headless EGL context (a GPU if there is one,\n"
      "else Mesa's llvmpipe); frames go to ffmpeg (H.264 MP4) or to PNG files with --frames.",
      {{"policy", "a checkpoint (expert or imitation policy); repeat for more tiles", true, ""},
       {"env", "robot (optional: the policies' robot)", true, ""},
       {"protocol", "gym or paper", true, "paper"},
       {"seconds", "simulated seconds (the video plays in real time)", true, "5"},
       {"fps", "frames per second", true, "30"},
       {"seed", "random seed", true, "0"},
       {"tile-width", "pixels per tile (even)", true, "480"},
       {"tile-height", "pixels per tile (even)", true, "360"},
       {"out", "the MP4 to write", true, ""},
       {"frames", "write frame_00000.png ... into this directory instead of (or besides) --out", true, ""}});
  if (!args.ParseOrPrintHelp(argv)) return 0;
  COPYCAT_CHECK_ARG(args.Has("policy"), "copycat render: --policy is required (once per tile)");
  COPYCAT_CHECK_ARG(args.Has("out") || args.Has("frames"),
                    "copycat render: give --out FILE.mp4 or --frames DIR");
  render::RenderOptions options;
  options.policies = args.GetAll("policy");
  if (args.Has("env")) options.robot = args.Get("env");
  options.protocol = EnumFromString<sim::Protocol>(args.Get("protocol"), "--protocol");
  options.seconds = args.GetDouble("seconds");
  options.fps = static_cast<int>(args.GetInt("fps"));
  options.seed = static_cast<uint64_t>(args.GetInt("seed"));
  options.tile_width = static_cast<int>(args.GetInt("tile-width"));
  options.tile_height = static_cast<int>(args.GetInt("tile-height"));
  render::RolloutRenderer renderer(options);
  std::cerr << "render: " << renderer.frame_count() << " frames of " << renderer.width() << "x"
            << renderer.height() << " on " << renderer.gl_description() << "\n";

  std::unique_ptr<render::Mp4Writer> video;
  if (args.Has("out")) {
    MakeParentDirs(args.Get("out"));
    video = std::make_unique<render::Mp4Writer>(args.Get("out"), renderer.width(), renderer.height(),
                                                options.fps);
  }
  const std::string frames = args.Has("frames") ? args.Get("frames") : "";
  if (!frames.empty()) std::filesystem::create_directories(frames);
  Progress progress("render", renderer.frame_count(), "frames");
  for (int k = 0; k < renderer.frame_count(); ++k) {
    const render::Image image = renderer.NextFrame();
    if (video != nullptr) video->Write(image);
    if (!frames.empty()) {
      char name[32];
      std::snprintf(name, sizeof(name), "/frame_%05d.png", k);
      WriteFileAtomic(frames + name, render::EncodePng(image), "frame");
    }
    progress.Add(1);
  }
  if (video != nullptr) video->Finish();
  progress.Finish();
  for (const render::TileStatus& t : renderer.tiles()) {
    std::cout << t.label << ": episode " << t.episode + 1 << ", return so far " << t.episode_return;
    for (double r : t.finished_returns) std::cout << ", ended one with " << r;
    std::cout << "\n";
  }
  if (video != nullptr) std::cerr << "render: wrote " << args.Get("out") << "\n";
  if (!frames.empty())
    std::cerr << "render: wrote " << renderer.frame_count() << " PNG frames to " << frames << "\n";
  return 0;
}

}  // namespace copycat::cli
