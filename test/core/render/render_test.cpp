// Headless rendering: MuJoCo's renderer on EGL, PNG frames, the ffmpeg MP4 and `copycat render`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "copycat/common/check.h"
#include "copycat/common/subprocess.h"
#include "copycat/render/rollout_renderer.h"
#include "copycat/render/video.h"

namespace copycat::render {
namespace {

const std::string kExpert = std::string(COPYCAT_SOURCE_DIR) + "/experts/hopper/expert.ckpt";

// Pixels of the hopper's body colour (rgba 0.8 0.6 0.4, lit): clearly red over green over blue.
int RobotPixels(const Image& image, int x0, int x1) {
  int n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = x0; x < x1; ++x) {
      const uint8_t* p = image.pixel(x, y);
      if (p[0] > p[1] + 20 && p[1] > p[2] + 20) ++n;
    }
  }
  return n;
}

int ChangedPixels(const Image& a, const Image& b) {
  int n = 0;
  for (size_t i = 0; i + 2 < a.rgb.size(); i += 3) {
    if (std::abs(a.rgb[i] - b.rgb[i]) + std::abs(a.rgb[i + 1] - b.rgb[i + 1]) +
            std::abs(a.rgb[i + 2] - b.rgb[i + 2]) >
        24)
      ++n;
  }
  return n;
}

TEST(Render, ThirtyHopperFramesShowTheRobotAndChange) {
  RenderOptions o;
  o.policies = {kExpert};
  o.seconds = 1.0;
  o.fps = 30;
  o.tile_width = 320;
  o.tile_height = 240;
  RolloutRenderer r(o);
  ASSERT_EQ(r.frame_count(), 30);
  ASSERT_EQ(r.width(), 320);
  ASSERT_EQ(r.height(), 240);
  Image previous;
  for (int k = 0; k < 30; ++k) {
    const Image frame = r.NextFrame();
    ASSERT_EQ(frame.rgb.size(), 3u * 320 * 240);
    // Not blank: the robot is there, and the picture has more than a background colour.
    EXPECT_GT(RobotPixels(frame, 0, 320), 400) << "frame " << k;
    int unlike_corner = 0;
    for (int y = 0; y < 240; ++y) {
      for (int x = 0; x < 320; ++x) unlike_corner += frame.pixel(x, y)[1] != frame.pixel(0, 0)[1];
    }
    EXPECT_GT(unlike_corner, 320 * 240 / 10) << "frame " << k;
    if (k > 0) {
      EXPECT_GT(ChangedPixels(previous, frame), 100) << "frames " << k - 1 << " and " << k;
    }
    previous = frame;
  }
  // 30 frames at 30 fps of a 2 ms step: the tile's clock is at 29/30 s = 483 steps.
  ASSERT_EQ(r.tiles().size(), 1u);
  EXPECT_EQ(r.tiles()[0].step, 483);
  EXPECT_EQ(r.tiles()[0].episode, 0);
  EXPECT_GT(r.tiles()[0].episode_return, 0);
}

TEST(Render, TilesOfOnePolicyOnOneSeedAreIdentical) {
  RenderOptions o;
  o.policies = {kExpert, kExpert};
  o.seconds = 0.2;
  o.tile_width = 320;
  o.tile_height = 240;
  RolloutRenderer r(o);
  ASSERT_EQ(r.width(), 640);
  Image last;
  for (int k = 0; k < r.frame_count(); ++k) last = r.NextFrame();
  // The same rollout in both tiles: the two halves agree up to the rasteriser's rounding at
  // another screen offset (seen: 1 level on about 40 channels).
  int differing = 0;
  for (int y = 0; y < 240; ++y) {
    for (int x = 0; x < 320; ++x) {
      for (int c = 0; c < 3; ++c) differing += std::abs(last.pixel(x, y)[c] - last.pixel(320 + x, y)[c]) > 2;
    }
  }
  EXPECT_EQ(differing, 0);
  EXPECT_GT(RobotPixels(last, 320, 640), 400);
  EXPECT_EQ(r.tiles()[0].episode_return, r.tiles()[1].episode_return);
}

TEST(Render, BadOptionsAreNamed) {
  RenderOptions o;
  EXPECT_THROW(
      {
        try {
          RolloutRenderer r(o);
        } catch (const InvalidArgument& e) {
          EXPECT_NE(std::string(e.what()).find("--policy"), std::string::npos) << e.what();
          throw;
        }
      },
      InvalidArgument);
  o.policies = {kExpert};
  o.tile_width = 321;
  EXPECT_THROW(RolloutRenderer{o}, InvalidArgument);
  o.tile_width = 320;
  o.robot = "walker2d";
  try {
    RolloutRenderer r(o);
    FAIL() << "a hopper policy rendered as walker2d";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("is for hopper, not walker2d"), std::string::npos) << e.what();
  }
  o.robot.clear();
  o.policies = {"/nonexistent/policy.ckpt"};
  EXPECT_THROW(RolloutRenderer{o}, InvalidArgument);
}

TEST(Render, PngRoundTripsAndBadPngIsNamed) {
  Image image;
  image.width = 7;
  image.height = 5;
  for (int i = 0; i < 7 * 5 * 3; ++i) image.rgb.push_back(static_cast<uint8_t>(i * 37));
  const std::string png = EncodePng(image);
  const Image back = DecodePng(png, "roundtrip.png");
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.rgb, image.rgb);
  try {
    DecodePng(png.substr(0, png.size() / 2), "half.png");
    FAIL() << "a truncated PNG was read";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("half.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DecodePng("GIF89a....", "x.gif"), InvalidArgument);
}

TEST(Render, APipeToAProgramThatExitedFailsInsteadOfKillingUs) {
  PipeToProcess p({"true"});
  std::string block(1 << 20, 'x');
  bool ok = true;
  for (int i = 0; i < 64 && ok; ++i) ok = p.Write(block.data(), block.size());
  EXPECT_FALSE(ok);
  EXPECT_EQ(p.Finish(), 0);
  EXPECT_THROW(PipeToProcess({"/nonexistent/program"}), InvalidArgument);
}

std::string Shell(const std::string& cmd, int* code) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  for (size_t n; (n = fread(buf.data(), 1, buf.size(), p)) > 0;) out.append(buf.data(), n);
  const int status = pclose(p);
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

// The bar in small: two tiles, an MP4 that ffprobe reads with seconds x fps frames.
TEST(Render, CliWritesATwoTileMp4ThatFfprobeCounts) {
  const std::string dir = ::testing::TempDir() + "/render_cli_" + std::to_string(::getpid());
  const std::string mp4 = dir + "/two tiles.mp4";
  int code = -1;
  const std::string out =
      Shell(std::string(COPYCAT_CLI) + " render --policy " + kExpert + " --policy " + kExpert +
                " --seconds 2 --fps 15 --tile-width 320 --tile-height 240 --out '" + mp4 + "' --frames '" +
                dir + "/frames' 2>&1",
            &code);
  ASSERT_EQ(code, 0) << out;
  const std::string probe = Shell(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,width,height,nb_read_frames,r_frame_rate -of csv=p=0 '" +
          mp4 + "'",
      &code);
  ASSERT_EQ(code, 0) << probe;
  EXPECT_EQ(probe, "h264,640,240,15/1,30\n");
  std::ifstream f(dir + "/frames/frame_00029.png", std::ios::binary);
  ASSERT_TRUE(f.good());
  std::stringstream bytes;
  bytes << f.rdbuf();
  const Image last = DecodePng(bytes.str(), "frame_00029.png");
  EXPECT_EQ(last.width, 640);
  EXPECT_GT(RobotPixels(last, 0, 320), 400);
  EXPECT_GT(RobotPixels(last, 320, 640), 400);
  std::system(("rm -rf '" + dir + "'").c_str());
}

}  // namespace
}  // namespace copycat::render
