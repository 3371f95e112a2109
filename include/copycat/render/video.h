// Frames and where they go: RGB images, PNG files, and an MP4 through ffmpeg.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace copycat {
class PipeToProcess;
}

namespace copycat::render {

// 8-bit RGB, rows top to bottom.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // 3 * width * height
  const uint8_t* pixel(int x, int y) const { return rgb.data() + 3 * (static_cast<size_t>(y) * width + x); }
};

// A PNG (8-bit RGB, zlib-compressed, no filter) of the image.
std::string EncodePng(const Image& image);
// Decodes what EncodePng writes (for tests and tools); throws InvalidArgument naming `what`
// for anything else.
Image DecodePng(const std::string& bytes, const std::string& what);

// An H.264 MP4 (yuv420p, playable everywhere) written by ffmpeg, which is started with an
// argument vector (no shell) and fed raw RGB frames on its stdin.
class Mp4Writer {
 public:
  // Width and height must be even (yuv420p). Throws InvalidArgument when ffmpeg is missing.
  Mp4Writer(const std::string& path, int width, int height, int fps);
  ~Mp4Writer();
  // Throws FailedPrecondition, naming the file, when ffmpeg stopped reading.
  void Write(const Image& frame);
  // Waits for ffmpeg; throws FailedPrecondition with the command when it failed.
  void Finish();
  // The command it runs, for messages and docs.
  const std::vector<std::string>& command() const { return command_; }

 private:
  std::string path_;
  int width_, height_;
  std::vector<std::string> command_;
  std::unique_ptr<PipeToProcess> ffmpeg_;
};

}  // namespace copycat::render
