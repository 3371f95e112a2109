#include "copycat/render/video.h"

#include <zlib.h>

#include <cstring>

#include "copycat/common/check.h"
#include "copycat/common/subprocess.h"

namespace copycat::render {
namespace {

constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

void PutU32(std::string* out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(static_cast<char>((v >> shift) & 0xff));
}

uint32_t GetU32(const std::string& s, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}

void PutChunk(std::string* out, const char type[4], const std::string& data) {
  PutU32(out, static_cast<uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  out->append(body);
  PutU32(out, static_cast<uint32_t>(
                  crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
}

}  // namespace

std::string EncodePng(const Image& image) {
  COPYCAT_CHECK_ARG(image.width > 0 && image.height > 0 &&
                        image.rgb.size() == 3 * static_cast<size_t>(image.width) * image.height,
                    "EncodePng: a ", image.width, "x", image.height, " image needs ",
                    3 * static_cast<size_t>(image.width) * image.height, " bytes, not ", image.rgb.size());
  // Each row: filter type 0 (none), then the row.
  const size_t row = 3 * static_cast<size_t>(image.width);
  std::string raw;
  raw.reserve((row + 1) * image.height);
  for (int y = 0; y < image.height; ++y) {
    raw.push_back('\0');
    raw.append(reinterpret_cast<const char*>(image.rgb.data() + y * row), row);
  }
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string compressed(size, '\0');
  COPYCAT_CHECK_ARG(
      compress2(reinterpret_cast<Bytef*>(&compressed[0]), &size, reinterpret_cast<const Bytef*>(raw.data()),
                static_cast<uLong>(raw.size()), 6) == Z_OK,
      "EncodePng: zlib failed");
  compressed.resize(size);
  std::string header;
  PutU32(&header, static_cast<uint32_t>(image.width));
  PutU32(&header, static_cast<uint32_t>(image.height));
  header += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit, RGB, deflate, filter 0, no interlace
  std::string out(reinterpret_cast<const char*>(kSignature), 8);
  PutChunk(&out, "IHDR", header);
  PutChunk(&out, "IDAT", compressed);
  PutChunk(&out, "IEND", "");
  return out;
}

Image DecodePng(const std::string& bytes, const std::string& what) {
  COPYCAT_CHECK_ARG(bytes.size() >= 8 && std::memcmp(bytes.data(), kSignature, 8) == 0, what,
                    ": not a PNG file");
  Image image;
  std::string idat;
  size_t at = 8;
  bool end = false;
  while (!end) {
    COPYCAT_CHECK_ARG(at + 12 <= bytes.size(), what, ": truncated PNG chunk at byte ", at);
    const uint32_t length = GetU32(bytes, at);
    COPYCAT_CHECK_ARG(at + 12 + static_cast<size_t>(length) <= bytes.size(), what, ": PNG chunk at byte ", at,
                      " runs past the end of the file");
    const std::string type = bytes.substr(at + 4, 4);
    const std::string data = bytes.substr(at + 8, length);
    if (type == "IHDR") {
      COPYCAT_CHECK_ARG(length == 13, what, ": IHDR of ", length, " bytes; expected 13");
      image.width = static_cast<int>(GetU32(data, 0));
      image.height = static_cast<int>(GetU32(data, 4));
      COPYCAT_CHECK_ARG(data[8] == 8 && data[9] == 2 && data[12] == 0, what,
                        ": only 8-bit RGB non-interlaced PNGs are read");
      COPYCAT_CHECK_ARG(image.width > 0 && image.height > 0 && image.width < 65536 && image.height < 65536,
                        what, ": PNG size ", image.width, "x", image.height, " is out of range");
    } else if (type == "IDAT") {
      idat += data;
    } else if (type == "IEND") {
      end = true;
    }
    at += 12 + length;
  }
  COPYCAT_CHECK_ARG(image.width > 0, what, ": PNG has no IHDR");
  const size_t row = 3 * static_cast<size_t>(image.width);
  std::string raw((row + 1) * image.height, '\0');
  uLongf size = static_cast<uLongf>(raw.size());
  COPYCAT_CHECK_ARG(
      uncompress(reinterpret_cast<Bytef*>(&raw[0]), &size, reinterpret_cast<const Bytef*>(idat.data()),
                 static_cast<uLong>(idat.size())) == Z_OK &&
          size == raw.size(),
      what, ": PNG image data does not inflate to ", raw.size(), " bytes");
  image.rgb.resize(row * image.height);
  for (int y = 0; y < image.height; ++y) {
    COPYCAT_CHECK_ARG(raw[y * (row + 1)] == '\0', what, ": PNG row ", y,
                      " uses a filter; only filter 0 is read");
    std::memcpy(image.rgb.data() + y * row, raw.data() + y * (row + 1) + 1, row);
  }
  return image;
}

Mp4Writer::Mp4Writer(const std::string& path, int width, int height, int fps)
    : path_(path), width_(width), height_(height) {
  COPYCAT_CHECK_ARG(width > 0 && height > 0 && width % 2 == 0 && height % 2 == 0, "video ", path, ": size ",
                    width, "x", height, " must be positive and even (H.264 yuv420p)");
  COPYCAT_CHECK_ARG(fps >= 1 && fps <= 240, "video ", path, ": fps ", fps, "; expected 1..240");
  command_ = {"ffmpeg",
              "-hide_banner",
              "-loglevel",
              "error",
              "-y",
              "-f",
              "rawvideo",
              "-pix_fmt",
              "rgb24",
              "-s",
              std::to_string(width) + "x" + std::to_string(height),
              "-r",
              std::to_string(fps),
              "-i",
              "-",
              "-an",
              "-c:v",
              "libx264",
              "-preset",
              "veryfast",
              "-crf",
              "20",
              "-pix_fmt",
              "yuv420p",
              "-movflags",
              "+faststart",
              path};
  ffmpeg_ = std::make_unique<PipeToProcess>(command_);
}

Mp4Writer::~Mp4Writer() = default;

void Mp4Writer::Write(const Image& frame) {
  COPYCAT_CHECK_ARG(frame.width == width_ && frame.height == height_, "video ", path_, ": a ", frame.width,
                    "x", frame.height, " frame; the video is ", width_, "x", height_);
  if (ffmpeg_ == nullptr || !ffmpeg_->Write(frame.rgb.data(), frame.rgb.size())) {
    const int status = ffmpeg_ != nullptr ? ffmpeg_->Finish() : -1;
    ffmpeg_.reset();
    throw FailedPrecondition(StrCat("video ", path_, ": ffmpeg stopped reading frames (exit status ", status,
                                    "); command: ", QuoteCommand(command_)));
  }
}

void Mp4Writer::Finish() {
  if (ffmpeg_ == nullptr) return;
  const int status = ffmpeg_->Finish();
  ffmpeg_.reset();
  if (status != 0) {
    throw FailedPrecondition(StrCat("video ", path_, ": ffmpeg failed with exit status ", status,
                                    "; command: ", QuoteCommand(command_)));
  }
}

}  // namespace copycat::render
