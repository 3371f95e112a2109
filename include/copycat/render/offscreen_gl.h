// A headless OpenGL context for MuJoCo's renderer: EGL with no window and no X server.
//
// EGL rather than OSMesa or Xvfb + GLFW: the same code uses a GPU when the machine has one
// (an EGL device) and Mesa's software rasteriser (llvmpipe, Debian's libegl-mesa0 +
// libgl1-mesa-dri) when it has none, needs no display server, and is what MuJoCo's own
// Python bindings use headless (MUJOCO_GL=egl). OSMesa is software-only and is being
// removed from Mesa; an Xvfb window needs a server process per render.
#pragma once

#include <string>

namespace copycat::render {

class OffscreenGl {
 public:
  // Creates a desktop-OpenGL (compatibility profile) context and makes it current on this
  // thread. Throws FailedPrecondition, naming what EGL reported, when no display or context
  // can be made.
  OffscreenGl();
  ~OffscreenGl();
  OffscreenGl(const OffscreenGl&) = delete;
  OffscreenGl& operator=(const OffscreenGl&) = delete;

  // What it runs on, e.g. "EGL 1.5 (device 0) / llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& description() const { return description_; }

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string description_;
};

}  // namespace copycat::render
