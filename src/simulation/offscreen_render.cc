#include "foothold/simulation/offscreen_render.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <memory>
#include <sstream>

#include "foothold/base/error.h"
#include "world_mujoco.h"

namespace foothold {
namespace {

// The EGL entry points used, from libEGL.so.1 opened at run time.
struct Egl {
  void* library{nullptr};
  PFNEGLGETPROCADDRESSPROC get_proc{nullptr};
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display{nullptr};
  PFNEGLINITIALIZEPROC initialize{nullptr};
  PFNEGLCHOOSECONFIGPROC choose_config{nullptr};
  PFNEGLBINDAPIPROC bind_api{nullptr};
  PFNEGLCREATECONTEXTPROC create_context{nullptr};
  PFNEGLMAKECURRENTPROC make_current{nullptr};
  PFNEGLDESTROYCONTEXTPROC destroy_context{nullptr};
  PFNEGLGETERRORPROC get_error{nullptr};
};

template <typename F>
F Symbol(void* library, const char* name) {
  return reinterpret_cast<F>(dlsym(library, name));
}

// Opens libEGL.so.1; the error names what is missing.
std::string LoadEgl(Egl& e) {
  e.library = dlopen("libEGL.so.1", RTLD_NOW | RTLD_GLOBAL);
  if (e.library == nullptr) return std::string("libEGL.so.1 cannot be opened: ") + dlerror();
  e.get_proc = Symbol<PFNEGLGETPROCADDRESSPROC>(e.library, "eglGetProcAddress");
  e.initialize = Symbol<PFNEGLINITIALIZEPROC>(e.library, "eglInitialize");
  e.choose_config = Symbol<PFNEGLCHOOSECONFIGPROC>(e.library, "eglChooseConfig");
  e.bind_api = Symbol<PFNEGLBINDAPIPROC>(e.library, "eglBindAPI");
  e.create_context = Symbol<PFNEGLCREATECONTEXTPROC>(e.library, "eglCreateContext");
  e.make_current = Symbol<PFNEGLMAKECURRENTPROC>(e.library, "eglMakeCurrent");
  e.destroy_context = Symbol<PFNEGLDESTROYCONTEXTPROC>(e.library, "eglDestroyContext");
  e.get_error = Symbol<PFNEGLGETERRORPROC>(e.library, "eglGetError");
  if (!e.get_proc || !e.initialize || !e.choose_config || !e.bind_api || !e.create_context ||
      !e.make_current || !e.destroy_context || !e.get_error) {
    return "libEGL.so.1 lacks an EGL 1.4 entry point";
  }
  e.get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(e.get_proc("eglGetPlatformDisplayEXT"));
  if (!e.get_platform_display) return "EGL has no eglGetPlatformDisplayEXT";
  return {};
}

std::string EglFailure(const Egl& e, const char* step) {
  std::ostringstream m;
  m << step << " failed (EGL error 0x" << std::hex << e.get_error() << ")";
  return m.str();
}

// An OpenGL context current on this thread, without a surface, and its teardown.
class EglContext {
 public:
  std::string Make() {
    if (std::string error = LoadEgl(egl_); !error.empty()) return error;
    display_ =
        egl_.get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY) return "no surfaceless EGL display (Mesa's EGL is needed)";
    EGLint major = 0, minor = 0;
    if (!egl_.initialize(display_, &major, &minor)) return EglFailure(egl_, "eglInitialize");
    const EGLint attributes[] = {EGL_RED_SIZE,
                                 8,
                                 EGL_GREEN_SIZE,
                                 8,
                                 EGL_BLUE_SIZE,
                                 8,
                                 EGL_DEPTH_SIZE,
                                 24,
                                 EGL_SURFACE_TYPE,
                                 EGL_PBUFFER_BIT,
                                 EGL_RENDERABLE_TYPE,
                                 EGL_OPENGL_BIT,
                                 EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!egl_.choose_config(display_, attributes, &config, 1, &count)) {
      return EglFailure(egl_, "eglChooseConfig");
    }
    if (count < 1) return "EGL offers no configuration with 8-bit RGB, 24-bit depth and OpenGL";
    if (!egl_.bind_api(EGL_OPENGL_API)) return EglFailure(egl_, "eglBindAPI(EGL_OPENGL_API)");
    context_ = egl_.create_context(display_, config, EGL_NO_CONTEXT, nullptr);
    if (context_ == EGL_NO_CONTEXT) return EglFailure(egl_, "eglCreateContext");
    if (!egl_.make_current(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      return EglFailure(egl_, "eglMakeCurrent without a surface");
    }
    return {};
  }
  ~EglContext() {
    if (context_ != EGL_NO_CONTEXT) {
      egl_.make_current(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      egl_.destroy_context(display_, context_);
    }
    // The display stays initialised and libEGL loaded for the process: eglTerminate makes Mesa
    // unload its driver, whose own allocations are then unreachable (the sanitizers report them
    // as leaks of an unknown module), and its drivers do not support being unloaded. A later
    // eglInitialize of the display is a no-op.
  }

 private:
  Egl egl_;
  EGLDisplay display_{EGL_NO_DISPLAY};
  EGLContext context_{EGL_NO_CONTEXT};
};

// MuJoCo's visualisation objects for one picture, freed in any case.
struct MujocoPicture {
  mjModel* model{nullptr};
  mjvScene scene;
  mjrContext context;
  MujocoPicture() {
    mjv_defaultScene(&scene);
    mjr_defaultContext(&context);
  }
  ~MujocoPicture() {
    mjr_freeContext(&context);
    mjv_freeScene(&scene);
    if (model) mj_deleteModel(model);
  }
};

// Rows of MuJoCo's buffer are bottom first; the picture's top first.
std::vector<std::uint8_t> FlipRows(const std::vector<std::uint8_t>& rgb, int width, int height) {
  std::vector<std::uint8_t> out(rgb.size());
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y) {
    std::copy_n(rgb.begin() + static_cast<std::ptrdiff_t>(row * (height - 1 - y)), row,
                out.begin() + static_cast<std::ptrdiff_t>(row * y));
  }
  return out;
}

}  // namespace

OffscreenRendering RenderOffscreen(World& world, const OffscreenView& view) {
  if (view.width_px < 16 || view.width_px > 2048 || view.height_px < 16 || view.height_px > 2048) {
    throw InputError("offscreen view: the image must be 16 to 2048 pixels a side");
  }
  OffscreenRendering out;
  EglContext gl;
  if (std::string error = gl.Make(); !error.empty()) {
    out.error = error;
    return out;
  }
  MujocoPicture p;
  p.model = mj_copyModel(nullptr, internal::WorldMujoco::Model(world));
  p.model->vis.global.offwidth = view.width_px;
  p.model->vis.global.offheight = view.height_px;
  // A brighter headlight than MuJoCo's default (ambient 0.1, diffuse 0.4): the scene has no
  // other light that reaches the robot's sides.
  for (int k = 0; k < 3; ++k) {
    p.model->vis.headlight.ambient[k] = 0.35f;
    p.model->vis.headlight.diffuse[k] = 0.6f;
  }
  mjv_makeScene(p.model, &p.scene, 4000);
  mjr_makeContext(p.model, &p.context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &p.context);
  if (p.context.currentBuffer != mjFB_OFFSCREEN || p.context.offWidth < view.width_px) {
    out.error = "MuJoCo could not make its offscreen framebuffer in the EGL context";
    return out;
  }
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  for (int k = 0; k < 3; ++k) camera.lookat[k] = view.lookat_W[k];
  camera.distance = view.distance_m;
  camera.azimuth = view.azimuth_deg;
  camera.elevation = view.elevation_deg;
  mjvOption option;
  mjv_defaultOption(&option);
  mjv_updateScene(p.model, internal::WorldMujoco::Data(world), &option, nullptr, &camera, mjCAT_ALL,
                  &p.scene);
  const mjrRect viewport{0, 0, view.width_px, view.height_px};
  mjr_render(viewport, &p.scene, &p.context);
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(view.width_px) * view.height_px * 3);
  mjr_readPixels(rgb.data(), nullptr, viewport, &p.context);
  out.width = view.width_px;
  out.height = view.height_px;
  out.rgb = FlipRows(rgb, view.width_px, view.height_px);
  return out;
}

}  // namespace foothold
