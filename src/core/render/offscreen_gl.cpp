#include "copycat/render/offscreen_gl.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <vector>

#include "copycat/common/check.h"

namespace copycat::render {
namespace {

// glGetString without linking libGL: MuJoCo loads the GL entry points through EGL too.
using GetStringFn = const unsigned char* (*)(unsigned int);
constexpr unsigned int kGlRenderer = 0x1F01;

std::string EglErrorName(EGLint e) {
  switch (e) {
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    default:
      return "EGL error " + std::to_string(e);
  }
}

// Returns an initialised display: the first EGL device that initialises (a GPU, or Mesa's
// software device), else Mesa's surfaceless platform. `which` says which one.
EGLDisplay OpenDisplay(std::string* which) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const std::string extensions = client != nullptr ? client : "";
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (get_platform_display != nullptr && query_devices != nullptr &&
      extensions.find("EGL_EXT_platform_device") != std::string::npos) {
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (query_devices(16, devices, &count) == EGL_TRUE) {
      for (EGLint i = 0; i < count; ++i) {
        EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr) == EGL_TRUE) {
          *which = "device " + std::to_string(i);
          return d;
        }
      }
    }
  }
  if (get_platform_display != nullptr &&
      extensions.find("EGL_MESA_platform_surfaceless") != std::string::npos) {
    EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr) == EGL_TRUE) {
      *which = "surfaceless";
      return d;
    }
  }
  throw FailedPrecondition(StrCat(
      "render: no EGL display could be initialised (", EglErrorName(eglGetError()), "; client extensions: '",
      extensions, "'). Install Debian's libegl-mesa0 and libgl1-mesa-dri (scripts/setup.sh does)"));
}

}  // namespace

OffscreenGl::OffscreenGl() {
  std::string which;
  EGLDisplay display = OpenDisplay(&which);
  display_ = display;
  // MuJoCo draws into its own framebuffer object, so no surface is made; a pbuffer-capable
  // config (the default asks for windows, which a device display has none of).
  const EGLint config_attributes[] = {EGL_SURFACE_TYPE,
                                      EGL_PBUFFER_BIT,
                                      EGL_RED_SIZE,
                                      8,
                                      EGL_GREEN_SIZE,
                                      8,
                                      EGL_BLUE_SIZE,
                                      8,
                                      EGL_ALPHA_SIZE,
                                      8,
                                      EGL_DEPTH_SIZE,
                                      24,
                                      EGL_RENDERABLE_TYPE,
                                      EGL_OPENGL_BIT,
                                      EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (eglChooseConfig(display, config_attributes, &config, 1, &configs) != EGL_TRUE || configs < 1) {
    eglTerminate(display);
    throw FailedPrecondition(StrCat("render: EGL (", which,
                                    ") has no RGBA8 + depth-24 desktop-OpenGL config (",
                                    EglErrorName(eglGetError()), ")"));
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    eglTerminate(display);
    throw FailedPrecondition(
        StrCat("render: EGL (", which, ") cannot bind desktop OpenGL (", EglErrorName(eglGetError()), ")"));
  }
  // The default context: a compatibility profile, which MuJoCo's fixed-function renderer needs.
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT ||
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
    const EGLint error = eglGetError();
    if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
    eglTerminate(display);
    throw FailedPrecondition(StrCat("render: EGL (", which, ") could not make an OpenGL context current (",
                                    EglErrorName(error), ")"));
  }
  context_ = context;
  EGLint major = 0, minor = 0;
  eglInitialize(display, &major, &minor);  // already initialised: reports the version only
  description_ = StrCat("EGL ", major, ".", minor, " (", which, ")");
  auto get_string = reinterpret_cast<GetStringFn>(eglGetProcAddress("glGetString"));
  if (get_string != nullptr) {
    const unsigned char* renderer = get_string(kGlRenderer);
    if (renderer != nullptr) description_ += StrCat(" / ", reinterpret_cast<const char*>(renderer));
  }
}

OffscreenGl::~OffscreenGl() {
  auto display = static_cast<EGLDisplay>(display_);
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display, static_cast<EGLContext>(context_));
  eglTerminate(display);
}

}  // namespace copycat::render
