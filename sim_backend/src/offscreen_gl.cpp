#include "openral_sim/offscreen_gl.hpp"

#include <dlfcn.h>
#include <link.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace openral::sim
{
namespace
{

// dlopen with RTLD_GLOBAL: MuJoCo's GL loader looks up eglGetProcAddress / OSMesaGetProcAddress
// in the global symbol table. RTLD_NODELETE: GL drivers register atexit handlers and thread-local
// state that outlive a dlclose, and a driver left mapped keeps its name in sanitizer reports.
/// Keeps every DRI driver that is loaded now mapped until the process ends. Mesa unloads its
/// driver at eglTerminate and loads it again at the next eglInitialize; the driver's allocations
/// it never frees then show in LeakSanitizer reports from a module without a name. Not tick-safe.
void pin_loaded_dri_drivers()
{
  std::vector<std::string> drivers;
  ::dl_iterate_phdr(
      [](dl_phdr_info * info, std::size_t, void * out) {
        const std::string_view name = info->dlpi_name != nullptr ? info->dlpi_name : "";
        constexpr std::string_view kSuffix = "_dri.so";
        if (name.size() > kSuffix.size() && name.substr(name.size() - kSuffix.size()) == kSuffix) {
          static_cast<std::vector<std::string> *>(out)->emplace_back(name);
        }
        return 0;
      },
      &drivers);
  for (const auto & d : drivers) {
    (void)::dlopen(d.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);  // never closed: pinned
  }
}

class Library
{
public:
  Library(std::initializer_list<const char *> names, const char * what) : what_(what)
  {
    std::string tried;
    for (const char * n : names) {
      handle_ = ::dlopen(n, RTLD_NOW | RTLD_GLOBAL | RTLD_NODELETE);
      if (handle_ != nullptr) return;
      const char * e = ::dlerror();
      tried += std::string(tried.empty() ? "" : "; ") + (e ? e : n);
    }
    throw GlUnavailable(std::string(what) + ": cannot load the library: " + tried);
  }
  Library(const Library &) = delete;
  Library & operator=(const Library &) = delete;
  ~Library() { ::dlclose(handle_); }

  template <typename Fn>
  Fn sym(const char * n) const
  {
    void * p = ::dlsym(handle_, n);
    if (p == nullptr) throw GlUnavailable(std::string(what_) + ": missing symbol " + n);
    return reinterpret_cast<Fn>(p);
  }

private:
  void * handle_ = nullptr;
  const char * what_;
};

// EGL with no surface (EGL_MESA_platform_surfaceless + EGL_KHR_surfaceless_context): MuJoCo
// draws into its own framebuffer object, so no window system is involved.
class EglContext final : public OffscreenGl
{
  using Display = void *;
  using Config = void *;
  using Context = void *;
  using GetProc = void * (*)(const char *);
  using GetPlatformDisplay = Display (*)(unsigned int, void *, const int *);
  using Initialize = unsigned int (*)(Display, int *, int *);
  using ChooseConfig = unsigned int (*)(Display, const int *, Config *, int, int *);
  using BindApi = unsigned int (*)(unsigned int);
  using CreateContext = Context (*)(Display, Config, Context, const int *);
  using MakeCurrent = unsigned int (*)(Display, void *, void *, Context);
  using DestroyContext = unsigned int (*)(Display, Context);
  using Terminate = unsigned int (*)(Display);
  using GetError = int (*)();
  using QueryString = const char * (*)(Display, int);

  static constexpr unsigned int kPlatformSurfaceless = 0x31DD;  // EGL_PLATFORM_SURFACELESS_MESA
  static constexpr int kNone = 0x3038;
  static constexpr int kSurfaceType = 0x3033;
  static constexpr int kPbufferBit = 0x0001;
  static constexpr int kRenderableType = 0x3040;
  static constexpr int kOpenGlBit = 0x0008;
  static constexpr int kRedSize = 0x3024;
  static constexpr int kGreenSize = 0x3023;
  static constexpr int kBlueSize = 0x3022;
  static constexpr int kDepthSize = 0x3025;
  static constexpr unsigned int kOpenGlApi = 0x30A2;
  static constexpr int kExtensions = 0x3055;

public:
  EglContext() : lib_({"libEGL.so.1", "libEGL.so"}, "EGL")
  {
    get_proc_ = lib_.sym<GetProc>("eglGetProcAddress");
    auto get_error = lib_.sym<GetError>("eglGetError");
    auto fail = [&](const std::string & what) {
      char code[16];
      std::snprintf(code, sizeof code, "0x%04X", static_cast<unsigned>(get_error()));
      return GlUnavailable("EGL: " + what + " (EGL error " + code + ")");
    };
    const char * client_ext = lib_.sym<QueryString>("eglQueryString")(nullptr, kExtensions);
    if (client_ext == nullptr ||
        std::strstr(client_ext, "EGL_MESA_platform_surfaceless") == nullptr) {
      throw GlUnavailable("EGL: EGL_MESA_platform_surfaceless is not supported");
    }
    auto get_display = reinterpret_cast<GetPlatformDisplay>(get_proc_("eglGetPlatformDisplayEXT"));
    if (get_display == nullptr) throw GlUnavailable("EGL: no eglGetPlatformDisplayEXT");
    terminate_ = lib_.sym<Terminate>("eglTerminate");
    destroy_ = lib_.sym<DestroyContext>("eglDestroyContext");
    make_current_ = lib_.sym<MakeCurrent>("eglMakeCurrent");
    display_ = get_display(kPlatformSurfaceless, nullptr, nullptr);
    int major = 0;
    int minor = 0;
    if (display_ == nullptr ||
        lib_.sym<Initialize>("eglInitialize")(display_, &major, &minor) == 0) {
      throw fail("cannot initialise the surfaceless display");
    }
    pin_loaded_dri_drivers();
    const int attribs[] = {kSurfaceType, kPbufferBit, kRenderableType, kOpenGlBit, kRedSize,   8,
                           kGreenSize,   8,           kBlueSize,       8,          kDepthSize, 24,
                           kNone};
    Config config = nullptr;
    int count = 0;
    if (lib_.sym<ChooseConfig>("eglChooseConfig")(display_, attribs, &config, 1, &count) == 0 ||
        count < 1) {
      terminate_(display_);
      throw fail("no RGB8 + depth24 desktop-OpenGL config");
    }
    if (lib_.sym<BindApi>("eglBindAPI")(kOpenGlApi) == 0) {
      terminate_(display_);
      throw fail("eglBindAPI(EGL_OPENGL_API) failed");
    }
    context_ = lib_.sym<CreateContext>("eglCreateContext")(display_, config, nullptr, nullptr);
    if (context_ == nullptr) {
      terminate_(display_);
      throw fail("eglCreateContext failed");
    }
    if (make_current_(display_, nullptr, nullptr, context_) == 0) {
      destroy_(display_, context_);
      terminate_(display_);
      throw fail("eglMakeCurrent without a surface failed");
    }
  }
  ~EglContext() override
  {
    make_current_(display_, nullptr, nullptr, nullptr);
    destroy_(display_, context_);
    terminate_(display_);
  }
  const char * name() const noexcept override { return "egl"; }

protected:
  void * proc(const char * fn) const override { return get_proc_(fn); }

private:
  Library lib_;
  GetProc get_proc_ = nullptr;
  Terminate terminate_ = nullptr;
  DestroyContext destroy_ = nullptr;
  MakeCurrent make_current_ = nullptr;
  Display display_ = nullptr;
  Context context_ = nullptr;
};

// OSMesa renders into a client buffer; MuJoCo still draws into its own framebuffer object.
class OsMesaContext final : public OffscreenGl
{
  using Context = void *;
  using CreateAttribs = Context (*)(const int *, Context);
  using MakeCurrent = unsigned char (*)(Context, void *, unsigned int, int, int);
  using Destroy = void (*)(Context);
  using GetProc = void * (*)(const char *);

  static constexpr int kFormat = 0x22;         // OSMESA_FORMAT
  static constexpr int kRgba = 0x1908;         // OSMESA_RGBA = GL_RGBA
  static constexpr int kDepthBits = 0x30;      // OSMESA_DEPTH_BITS
  static constexpr int kStencilBits = 0x31;    // OSMESA_STENCIL_BITS
  static constexpr int kProfile = 0x33;        // OSMESA_PROFILE
  static constexpr int kCompatProfile = 0x35;  // OSMESA_COMPAT_PROFILE
  static constexpr unsigned int kUnsignedByte = 0x1401;

public:
  OsMesaContext(int width, int height)
      : lib_({"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}, "OSMesa"),
        buffer_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4U)
  {
    get_proc_ = lib_.sym<GetProc>("OSMesaGetProcAddress");
    destroy_ = lib_.sym<Destroy>("OSMesaDestroyContext");
    const int attribs[] = {kFormat, kRgba,    kDepthBits,     24, kStencilBits,
                           8,       kProfile, kCompatProfile, 0};
    context_ = lib_.sym<CreateAttribs>("OSMesaCreateContextAttribs")(attribs, nullptr);
    if (context_ == nullptr) throw GlUnavailable("OSMesa: OSMesaCreateContextAttribs failed");
    if (lib_.sym<MakeCurrent>("OSMesaMakeCurrent")(context_, buffer_.data(), kUnsignedByte, width,
                                                   height) == 0) {
      destroy_(context_);
      throw GlUnavailable("OSMesa: OSMesaMakeCurrent failed");
    }
  }
  ~OsMesaContext() override { destroy_(context_); }
  const char * name() const noexcept override { return "osmesa"; }

protected:
  void * proc(const char * fn) const override { return get_proc_(fn); }

private:
  Library lib_;
  std::vector<unsigned char> buffer_;
  GetProc get_proc_ = nullptr;
  Destroy destroy_ = nullptr;
  Context context_ = nullptr;
};

std::unique_ptr<OffscreenGl> make_one(const std::string & kind, int width, int height)
{
  if (kind == "egl") return std::make_unique<EglContext>();
  if (kind == "osmesa") {
    // MuJoCo looks for eglGetProcAddress before OSMesaGetProcAddress: after a failed EGL attempt
    // libEGL's symbols would still be visible and MuJoCo would load the wrong entry points.
    if (::dlsym(RTLD_DEFAULT, "eglGetProcAddress") != nullptr) {
      throw GlUnavailable("OSMesa: libEGL is loaded in this process (ask for osmesa alone)");
    }
    return std::make_unique<OsMesaContext>(width, height);
  }
  throw hal::ConfigError("GL back end must be auto, egl or osmesa (got '" + kind + "')");
}

}  // namespace

std::string OffscreenGl::describe() const
{
  using GetString = const unsigned char * (*)(unsigned int);
  auto get = reinterpret_cast<GetString>(proc("glGetString"));
  if (get == nullptr) return name();
  auto str = [&](unsigned int e) {
    const unsigned char * s = get(e);
    return s ? std::string(reinterpret_cast<const char *>(s)) : std::string("?");
  };
  constexpr unsigned int kGlRenderer = 0x1F01;
  constexpr unsigned int kGlVersion = 0x1F02;
  return std::string(name()) + ": " + str(kGlRenderer) + ", OpenGL " + str(kGlVersion);
}

std::unique_ptr<OffscreenGl> make_offscreen_gl(std::string which, int width, int height)
{
  if (which.empty()) {
    const char * env = std::getenv("MUJOCO_GL");
    which = env != nullptr && *env != '\0' ? env : "auto";
  }
  const std::vector<std::string> order =
      which == "auto" ? std::vector<std::string>{"egl", "osmesa"} : std::vector<std::string>{which};
  std::string why;
  for (const std::string & kind : order) {
    try {
      return make_one(kind, width, height);
    } catch (const GlUnavailable & e) {
      why += std::string(why.empty() ? "" : "; ") + e.what();
    }
  }
  throw GlUnavailable("no OpenGL context for offscreen rendering: " + why);
}

}  // namespace openral::sim
