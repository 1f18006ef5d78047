// panda_mobile_render: render PNG frames of the panda_mobile MuJoCo scene from joint states.
//
//   xvfb-run -a panda_mobile_render --model sim_backend/models/panda_mobile.xml
//       --states frames.csv --out out_dir [--width 640 --height 480] [--gl auto|glfw|egl|osmesa]
//
// One CSV row per frame (header row first; columns are found by name, extra columns are
// ignored):
//   name,base_x,base_y,base_yaw,panda_joint1..panda_joint7,panda_gripper,
//   obj_x,obj_y,obj_z,obj_qx,obj_qy,obj_qz,obj_qw
// `name` is the output file stem (DIR/<name>.png), `panda_gripper` the finger opening [m]
// (each finger gets half), obj_* the pose of the graspable body's free joint with the
// quaternion in ROS order (x, y, z, w).
//
// GL context (--gl auto): GLFW with an invisible window when DISPLAY is set (e.g. under
// xvfb-run -a), else EGL without a surface (Mesa surfaceless platform), else OSMesa. The EGL
// and OSMesa libraries are opened at run time, so the binary needs neither to start.
//
// Exit codes: 0 ok, 1 bad arguments / input (model, CSV, joint names), 2 no GL context,
// 3 MuJoCo error, 4 output error or a failed --check. On failure the last stderr line says why.

#include <mujoco/mujoco.h>

#include <GLFW/glfw3.h>
#include <dlfcn.h>
#include <png.h>

#include <sys/stat.h>
#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace
{

constexpr int kExitUsage = 1;
constexpr int kExitNoGl = 2;
constexpr int kExitMujoco = 3;
constexpr int kExitOutput = 4;

// An error with the exit code it maps to; main prints what() as the last stderr line.
struct Failure : std::runtime_error
{
  Failure(int code_in, const std::string & what) : std::runtime_error(what), code(code_in) {}
  int code;
};

// ---------------------------------------------------------------------------------------------
// MuJoCo handles.

struct ModelDeleter
{
  void operator()(mjModel * m) const noexcept { mj_deleteModel(m); }
};
struct DataDeleter
{
  void operator()(mjData * d) const noexcept { mj_deleteData(d); }
};
struct SceneDeleter
{
  void operator()(mjvScene * s) const noexcept
  {
    mjv_freeScene(s);
    delete s;
  }
};
// Frees GL objects: must run while the GL context is still current (declared after it).
struct RenderContextDeleter
{
  void operator()(mjrContext * c) const noexcept
  {
    mjr_freeContext(c);
    delete c;
  }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;
using ScenePtr = std::unique_ptr<mjvScene, SceneDeleter>;
using RenderContextPtr = std::unique_ptr<mjrContext, RenderContextDeleter>;

// mju_error would otherwise print and exit(1); make the exit code and message ours.
void on_mujoco_error(const char * msg)
{
  std::fprintf(stderr, "panda_mobile_render: MuJoCo error: %s\n", msg);
  std::fflush(stderr);
  std::_Exit(kExitMujoco);
}
void on_mujoco_warning(const char * msg)
{
  std::fprintf(stderr, "panda_mobile_render: MuJoCo warning: %s\n", msg);
}

ModelPtr load_model(const std::string & path)
{
  struct stat st
  {
  };
  if (::stat(path.c_str(), &st) != 0) {
    throw Failure(kExitUsage, "model file not found: " + path + " (" + std::strerror(errno) + ")");
  }
  std::array<char, 1024> err{};
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, err.data(), static_cast<int>(err.size())));
  if (!m) {
    throw Failure(kExitUsage, "cannot load MJCF " + path + ": " + err.data());
  }
  return m;
}

// ---------------------------------------------------------------------------------------------
// GL contexts. Each one makes itself current on construction and throws Failure(kExitNoGl).

class GlContext
{
public:
  GlContext() = default;
  GlContext(const GlContext &) = delete;
  GlContext & operator=(const GlContext &) = delete;
  virtual ~GlContext() = default;
  virtual const char * name() const noexcept = 0;
  // GL_RENDERER / GL_VERSION of the current context, for the log.
  std::string describe() const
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

protected:
  virtual void * proc(const char * fn) const = 0;
};

std::string glfw_last_error;
void on_glfw_error(int code, const char * description)
{
  glfw_last_error = description ? description : ("GLFW error " + std::to_string(code));
}

class GlfwContext final : public GlContext
{
public:
  GlfwContext()
  {
    glfwSetErrorCallback(on_glfw_error);
    const char * display = std::getenv("DISPLAY");
    if (display == nullptr || *display == '\0') {
      throw Failure(kExitNoGl, "GLFW: DISPLAY is not set (run under xvfb-run -a)");
    }
    if (glfwInit() != GLFW_TRUE) {
      throw Failure(kExitNoGl, "GLFW: glfwInit failed: " + glfw_last_error);
    }
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    glfwWindowHint(GLFW_DOUBLEBUFFER, GLFW_FALSE);
    window_ = glfwCreateWindow(64, 64, "panda_mobile_render", nullptr, nullptr);
    if (window_ == nullptr) {
      std::string why = glfw_last_error;
      glfwTerminate();
      throw Failure(kExitNoGl, "GLFW: cannot create an OpenGL window on DISPLAY=" +
                                   std::string(display) + ": " + why);
    }
    glfwMakeContextCurrent(window_);
  }
  ~GlfwContext() override
  {
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  const char * name() const noexcept override { return "glfw"; }

protected:
  void * proc(const char * fn) const override
  {
    return reinterpret_cast<void *>(glfwGetProcAddress(fn));
  }

private:
  GLFWwindow * window_ = nullptr;
};

// dlopen with RTLD_GLOBAL: MuJoCo's loader looks up eglGetProcAddress / OSMesaGetProcAddress
// in the global symbol table first.
struct Library
{
  explicit Library(std::initializer_list<const char *> names, const char * what)
  {
    std::string tried;
    for (const char * n : names) {
      handle = ::dlopen(n, RTLD_NOW | RTLD_GLOBAL);
      if (handle != nullptr) return;
      const char * e = ::dlerror();
      tried += std::string(tried.empty() ? "" : "; ") + (e ? e : n);
    }
    throw Failure(kExitNoGl, std::string(what) + ": cannot load the library: " + tried);
  }
  Library(const Library &) = delete;
  Library & operator=(const Library &) = delete;
  ~Library() { ::dlclose(handle); }
  template <typename Fn>
  Fn sym(const char * n, const char * what) const
  {
    void * p = ::dlsym(handle, n);
    if (p == nullptr) throw Failure(kExitNoGl, std::string(what) + ": missing symbol " + n);
    return reinterpret_cast<Fn>(p);
  }
  void * handle = nullptr;
};

// EGL with no surface (EGL_MESA_platform_surfaceless + EGL_KHR_surfaceless_context): the
// renderer draws into MuJoCo's own offscreen framebuffer, so no window system is needed.
class EglContext final : public GlContext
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
    get_proc_ = lib_.sym<GetProc>("eglGetProcAddress", "EGL");
    auto get_error = lib_.sym<GetError>("eglGetError", "EGL");
    auto fail = [&](const std::string & what) {
      char code[16];
      std::snprintf(code, sizeof code, "0x%04X", static_cast<unsigned>(get_error()));
      return Failure(kExitNoGl, "EGL: " + what + " (EGL error " + code + ")");
    };
    auto query = lib_.sym<QueryString>("eglQueryString", "EGL");
    const char * client_ext = query(nullptr, kExtensions);
    if (client_ext == nullptr ||
        std::strstr(client_ext, "EGL_MESA_platform_surfaceless") == nullptr) {
      throw Failure(kExitNoGl, "EGL: EGL_MESA_platform_surfaceless is not supported");
    }
    auto get_display = reinterpret_cast<GetPlatformDisplay>(get_proc_("eglGetPlatformDisplayEXT"));
    if (get_display == nullptr) throw Failure(kExitNoGl, "EGL: no eglGetPlatformDisplayEXT");
    terminate_ = lib_.sym<Terminate>("eglTerminate", "EGL");
    destroy_ = lib_.sym<DestroyContext>("eglDestroyContext", "EGL");
    make_current_ = lib_.sym<MakeCurrent>("eglMakeCurrent", "EGL");
    display_ = get_display(kPlatformSurfaceless, nullptr, nullptr);
    int major = 0;
    int minor = 0;
    if (display_ == nullptr ||
        lib_.sym<Initialize>("eglInitialize", "EGL")(display_, &major, &minor) == 0) {
      display_ = nullptr;
      throw fail("cannot initialise the surfaceless display");
    }
    const int config_attribs[] = {
        kSurfaceType, kPbufferBit, kRenderableType, kOpenGlBit, kRedSize, 8, kGreenSize, 8,
        kBlueSize,    8,           kDepthSize,      24,         kNone};
    Config config = nullptr;
    int count = 0;
    if (lib_.sym<ChooseConfig>("eglChooseConfig", "EGL")(display_, config_attribs, &config, 1,
                                                         &count) == 0 ||
        count < 1) {
      terminate_(display_);
      throw fail("no RGB8 + depth24 desktop-OpenGL config");
    }
    if (lib_.sym<BindApi>("eglBindAPI", "EGL")(kOpenGlApi) == 0) {
      terminate_(display_);
      throw fail("eglBindAPI(EGL_OPENGL_API) failed");
    }
    context_ =
        lib_.sym<CreateContext>("eglCreateContext", "EGL")(display_, config, nullptr, nullptr);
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

// OSMesa (Mesa's off-screen software rasteriser): renders into a client buffer.
class OsMesaContext final : public GlContext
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
    get_proc_ = lib_.sym<GetProc>("OSMesaGetProcAddress", "OSMesa");
    destroy_ = lib_.sym<Destroy>("OSMesaDestroyContext", "OSMesa");
    const int attribs[] = {kFormat, kRgba,    kDepthBits,     24, kStencilBits,
                           8,       kProfile, kCompatProfile, 0};
    context_ = lib_.sym<CreateAttribs>("OSMesaCreateContextAttribs", "OSMesa")(attribs, nullptr);
    if (context_ == nullptr) throw Failure(kExitNoGl, "OSMesa: OSMesaCreateContextAttribs failed");
    if (lib_.sym<MakeCurrent>("OSMesaMakeCurrent", "OSMesa")(context_, buffer_.data(),
                                                             kUnsignedByte, width, height) == 0) {
      destroy_(context_);
      throw Failure(kExitNoGl, "OSMesa: OSMesaMakeCurrent failed");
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

// "auto": GLFW if DISPLAY is set, then EGL (surfaceless), then OSMesa. Every failure is kept
// for the message.
std::unique_ptr<GlContext> make_gl_context(const std::string & which, int width, int height)
{
  std::vector<std::string> order;
  if (which == "auto") {
    const char * display = std::getenv("DISPLAY");
    if (display != nullptr && *display != '\0') order.emplace_back("glfw");
    order.emplace_back("egl");
    order.emplace_back("osmesa");
  } else {
    order.push_back(which);
  }
  std::string why;
  for (const std::string & kind : order) {
    try {
      if (kind == "glfw") return std::make_unique<GlfwContext>();
      if (kind == "egl") return std::make_unique<EglContext>();
      if (kind == "osmesa") {
        // MuJoCo looks for eglGetProcAddress before OSMesaGetProcAddress; a failed EGL attempt
        // must not leave libEGL's symbols visible or MuJoCo would load the wrong entry points.
        if (::dlsym(RTLD_DEFAULT, "eglGetProcAddress") != nullptr) {
          throw Failure(kExitNoGl,
                        "OSMesa: libEGL is still loaded after the failed EGL attempt "
                        "(use --gl osmesa)");
        }
        return std::make_unique<OsMesaContext>(width, height);
      }
      throw Failure(kExitUsage, "--gl must be auto, glfw, egl or osmesa (got '" + kind + "')");
    } catch (const Failure & f) {
      if (f.code != kExitNoGl) throw;
      why += std::string(why.empty() ? "" : "; ") + f.what();
    }
  }
  throw Failure(kExitNoGl, "no OpenGL context for offscreen rendering: " + why);
}

// ---------------------------------------------------------------------------------------------
// Input: the CSV of states.

constexpr std::array<const char *, 10> kScalarJoints = {
    "base_x",       "base_y",       "base_yaw",     "panda_joint1", "panda_joint2",
    "panda_joint3", "panda_joint4", "panda_joint5", "panda_joint6", "panda_joint7"};
constexpr std::array<const char *, 7> kObjectColumns = {"obj_x",  "obj_y",  "obj_z", "obj_qx",
                                                        "obj_qy", "obj_qz", "obj_qw"};
constexpr const char * kGripperColumn = "panda_gripper";

struct FrameState
{
  std::string name;
  std::array<double, kScalarJoints.size()> joints{};
  double gripper = 0.0;
  std::array<double, kObjectColumns.size()> object{};  // x y z qx qy qz qw (ROS order)
};

std::vector<std::string> split_csv_line(const std::string & line)
{
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

bool valid_stem(const std::string & s)
{
  if (s.empty() || s == "." || s == "..") return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
  });
}

std::vector<FrameState> read_states(const std::string & path)
{
  std::ifstream in(path);
  if (!in)
    throw Failure(kExitUsage, "cannot open states CSV " + path + ": " + std::strerror(errno));
  std::string line;
  if (!std::getline(in, line)) throw Failure(kExitUsage, "states CSV " + path + " is empty");
  const std::vector<std::string> header = split_csv_line(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (!col.emplace(header[i], i).second) {
      throw Failure(kExitUsage, path + ": duplicate column '" + header[i] + "'");
    }
  }
  auto need = [&](const char * c) {
    auto it = col.find(c);
    if (it == col.end())
      throw Failure(kExitUsage, path + ": missing column '" + std::string(c) + "'");
    return it->second;
  };
  const std::size_t name_col = need("name");
  std::array<std::size_t, kScalarJoints.size()> joint_cols{};
  for (std::size_t j = 0; j < kScalarJoints.size(); ++j) joint_cols[j] = need(kScalarJoints[j]);
  const std::size_t gripper_col = need(kGripperColumn);
  std::array<std::size_t, kObjectColumns.size()> object_cols{};
  for (std::size_t j = 0; j < kObjectColumns.size(); ++j) object_cols[j] = need(kObjectColumns[j]);

  std::vector<FrameState> frames;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = split_csv_line(line);
    const std::string where = path + ":" + std::to_string(line_no);
    if (cells.size() != header.size()) {
      throw Failure(kExitUsage, where + ": " + std::to_string(cells.size()) +
                                    " cells, header has " + std::to_string(header.size()));
    }
    auto number = [&](std::size_t c) {
      const std::string & s = cells[c];
      char * end = nullptr;
      errno = 0;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) {
        throw Failure(kExitUsage,
                      where + ": column '" + header[c] + "' is not a finite number: '" + s + "'");
      }
      return v;
    };
    FrameState f;
    f.name = cells[name_col];
    if (!valid_stem(f.name)) {
      throw Failure(kExitUsage,
                    where + ": name '" + f.name + "' is not a plain file stem ([A-Za-z0-9_.-]+)");
    }
    for (std::size_t j = 0; j < joint_cols.size(); ++j) f.joints[j] = number(joint_cols[j]);
    f.gripper = number(gripper_col);
    for (std::size_t j = 0; j < object_cols.size(); ++j) f.object[j] = number(object_cols[j]);
    frames.push_back(std::move(f));
  }
  if (frames.empty()) throw Failure(kExitUsage, "states CSV " + path + " has a header but no rows");
  return frames;
}

// ---------------------------------------------------------------------------------------------
// State → qpos, by joint name.

int joint_qpos(const mjModel * m, const char * name, std::initializer_list<int> types)
{
  const int id = mj_name2id(m, mjOBJ_JOINT, name);
  if (id < 0) throw Failure(kExitUsage, std::string("model has no joint named '") + name + "'");
  const int type = m->jnt_type[id];
  if (std::find(types.begin(), types.end(), type) == types.end()) {
    throw Failure(kExitUsage, std::string("joint '") + name + "' has an unexpected type " +
                                  std::to_string(type));
  }
  return m->jnt_qposadr[id];
}

struct QposMap
{
  QposMap(const mjModel * m, const std::string & object_joint)
  {
    for (std::size_t j = 0; j < kScalarJoints.size(); ++j) {
      joints[j] = joint_qpos(m, kScalarJoints[j], {mjJNT_SLIDE, mjJNT_HINGE});
    }
    finger1 = joint_qpos(m, "panda_finger_joint1", {mjJNT_SLIDE});
    finger2 = joint_qpos(m, "panda_finger_joint2", {mjJNT_SLIDE});
    object = joint_qpos(m, object_joint.c_str(), {mjJNT_FREE});
  }
  void apply(const FrameState & f, mjData * d) const
  {
    for (std::size_t j = 0; j < joints.size(); ++j) d->qpos[joints[j]] = f.joints[j];
    d->qpos[finger1] = 0.5 * f.gripper;
    d->qpos[finger2] = 0.5 * f.gripper;
    const auto & o = f.object;
    const double n = std::sqrt(o[3] * o[3] + o[4] * o[4] + o[5] * o[5] + o[6] * o[6]);
    if (!(n > 1e-9)) throw Failure(kExitUsage, "frame '" + f.name + "': object quaternion is zero");
    d->qpos[object + 0] = o[0];
    d->qpos[object + 1] = o[1];
    d->qpos[object + 2] = o[2];
    d->qpos[object + 3] = o[6] / n;  // MuJoCo: w x y z
    d->qpos[object + 4] = o[3] / n;
    d->qpos[object + 5] = o[4] / n;
    d->qpos[object + 6] = o[5] / n;
  }
  std::array<int, kScalarJoints.size()> joints{};
  int finger1 = -1;
  int finger2 = -1;
  int object = -1;
};

// ---------------------------------------------------------------------------------------------
// Output.

void write_png(const std::string & path, const std::vector<unsigned char> & rgb_top_down, int w,
               int h)
{
  std::FILE * fp = std::fopen(path.c_str(), "wb");
  if (fp == nullptr)
    throw Failure(kExitOutput, "cannot write " + path + ": " + std::strerror(errno));
  std::unique_ptr<std::FILE, int (*)(std::FILE *)> file(fp, &std::fclose);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    throw Failure(kExitOutput, "libpng: out of memory");
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) {
    rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(
        rgb_top_down.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w) * 3U);
  }
  // libpng reports errors by longjmp; nothing with a destructor lives between here and there.
  if (setjmp(png_jmpbuf(png))) {  // NOLINT(cert-err52-cpp)
    png_destroy_write_struct(&png, &info);
    throw Failure(kExitOutput, "libpng: failed to write " + path);
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(fp) != 0)
    throw Failure(kExitOutput, "cannot write " + path + ": " + std::strerror(errno));
}

// ---------------------------------------------------------------------------------------------
// Command line.

struct Options
{
  std::string model;
  std::string states;
  std::string out;
  int width = 640;
  int height = 480;
  std::string gl = "auto";
  std::string camera;  // a named model camera; empty = the free camera below
  std::array<double, 3> lookat = {0.78, 0.0, 0.74};
  double distance = 1.35;
  double azimuth = 130.0;    // degrees; 90 = looking along +y, 180 = along -x (from in front)
  double elevation = -18.0;  // degrees; negative = looking down
  std::string object_joint = "kettle_free";
  bool check = false;
};

constexpr const char * kUsage =
    "usage: panda_mobile_render --model MJCF --states CSV --out DIR [options]\n"
    "  --width N, --height N      image size (default 640 x 480)\n"
    "  --gl auto|glfw|egl|osmesa  GL context (auto: glfw if DISPLAY is set, then egl, then "
    "osmesa)\n"
    "  --camera NAME              render from a camera defined in the model\n"
    "  --lookat X,Y,Z             free camera target [m]      (default 0.78,0,0.74)\n"
    "  --distance D               free camera distance [m]    (default 1.35)\n"
    "  --azimuth DEG              free camera azimuth         (default 130)\n"
    "  --elevation DEG            free camera elevation       (default -18)\n"
    "  --object-joint NAME        free joint of the object    (default kettle_free)\n"
    "  --check                    fail (exit 4) if an image has fewer than 16 distinct colours\n"
    "CSV columns: name,base_x,base_y,base_yaw,panda_joint1..panda_joint7,panda_gripper,\n"
    "             obj_x,obj_y,obj_z,obj_qx,obj_qy,obj_qz,obj_qw  (quaternion x,y,z,w)\n";

double parse_double(const std::string & flag, const std::string & s)
{
  char * end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) {
    throw Failure(kExitUsage, flag + " expects a number, got '" + s + "'");
  }
  return v;
}

Options parse_args(int argc, char ** argv)
{
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw Failure(kExitUsage, a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (a == "--model") {
      o.model = value();
    } else if (a == "--states") {
      o.states = value();
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--width" || a == "--height") {
      const double v = parse_double(a, value());
      if (v < 16 || v > 8192 || v != std::floor(v))
        throw Failure(kExitUsage, a + " must be an integer in [16, 8192]");
      (a == "--width" ? o.width : o.height) = static_cast<int>(v);
    } else if (a == "--gl") {
      o.gl = value();
      if (o.gl != "auto" && o.gl != "glfw" && o.gl != "egl" && o.gl != "osmesa") {
        throw Failure(kExitUsage, "--gl must be auto, glfw, egl or osmesa (got '" + o.gl + "')");
      }
    } else if (a == "--camera") {
      o.camera = value();
    } else if (a == "--lookat") {
      const std::vector<std::string> xyz = split_csv_line(value());
      if (xyz.size() != 3) throw Failure(kExitUsage, "--lookat expects X,Y,Z");
      for (std::size_t k = 0; k < 3; ++k) o.lookat[k] = parse_double(a, xyz[k]);
    } else if (a == "--distance") {
      o.distance = parse_double(a, value());
      if (!(o.distance > 0)) throw Failure(kExitUsage, "--distance must be positive");
    } else if (a == "--azimuth") {
      o.azimuth = parse_double(a, value());
    } else if (a == "--elevation") {
      o.elevation = parse_double(a, value());
    } else if (a == "--object-joint") {
      o.object_joint = value();
    } else if (a == "--check") {
      o.check = true;
    } else {
      throw Failure(kExitUsage, "unknown argument '" + a + "' (see --help)");
    }
  }
  if (o.model.empty() || o.states.empty() || o.out.empty()) {
    throw Failure(kExitUsage, "--model, --states and --out are required (see --help)");
  }
  return o;
}

std::size_t distinct_colours(const std::vector<unsigned char> & rgb, std::size_t limit)
{
  std::vector<std::uint32_t> seen;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    const std::uint32_t c =
        (std::uint32_t{rgb[i]} << 16U) | (std::uint32_t{rgb[i + 1]} << 8U) | rgb[i + 2];
    if (std::find(seen.begin(), seen.end(), c) == seen.end()) {
      seen.push_back(c);
      if (seen.size() >= limit) break;
    }
  }
  return seen.size();
}

int run(int argc, char ** argv)
{
  const Options opt = parse_args(argc, argv);
  mju_user_error = on_mujoco_error;
  mju_user_warning = on_mujoco_warning;

  // Input first: a bad CSV or model fails before any GL work.
  const std::vector<FrameState> frames = read_states(opt.states);
  ModelPtr model = load_model(opt.model);
  const QposMap qmap(model.get(), opt.object_joint);
  int camera_id = -1;
  if (!opt.camera.empty()) {
    camera_id = mj_name2id(model.get(), mjOBJ_CAMERA, opt.camera.c_str());
    if (camera_id < 0) throw Failure(kExitUsage, "model has no camera named '" + opt.camera + "'");
  }
  DataPtr data(mj_makeData(model.get()));
  if (!data) throw Failure(kExitMujoco, "mj_makeData failed");
  const int home = mj_name2id(model.get(), mjOBJ_KEY, "home");
  struct stat st
  {
  };
  if (::stat(opt.out.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    if (::mkdir(opt.out.c_str(), 0755) != 0) {
      throw Failure(kExitOutput,
                    "cannot create output directory " + opt.out + ": " + std::strerror(errno));
    }
  }

  // The offscreen framebuffer is sized from the model's visual/global settings.
  model->vis.global.offwidth = std::max(model->vis.global.offwidth, opt.width);
  model->vis.global.offheight = std::max(model->vis.global.offheight, opt.height);
  const auto t_gl = std::chrono::steady_clock::now();
  const std::unique_ptr<GlContext> gl = make_gl_context(opt.gl, opt.width, opt.height);
  RenderContextPtr con(new mjrContext);
  mjr_defaultContext(con.get());
  mjr_makeContext(model.get(), con.get(), mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, con.get());
  if (con->currentBuffer != mjFB_OFFSCREEN) {
    throw Failure(kExitNoGl,
                  std::string("offscreen framebuffer unavailable in ") + gl->name() + " context");
  }
  ScenePtr scene(new mjvScene);
  mjv_defaultScene(scene.get());
  mjv_makeScene(model.get(), scene.get(), 2000);
  const double setup_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_gl).count();
  std::printf("panda_mobile_render: %s (setup %.0f ms)\n", gl->describe().c_str(), setup_ms);

  mjvOption vopt;
  mjv_defaultOption(&vopt);
  // The model draws the hand, the table top, the floor and the kettle with its collision geoms
  // (group 3, hidden by default); sites (grip_site, handle site) are markers, not scenery.
  for (int g = 0; g < mjNGROUP; ++g) {
    vopt.geomgroup[g] = g <= 3 ? 1 : 0;
    vopt.sitegroup[g] = 0;
  }
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  if (camera_id >= 0) {
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid = camera_id;
  } else {
    cam.type = mjCAMERA_FREE;
    for (int k = 0; k < 3; ++k) cam.lookat[k] = opt.lookat[static_cast<std::size_t>(k)];
    cam.distance = opt.distance;
    cam.azimuth = opt.azimuth;
    cam.elevation = opt.elevation;
  }
  const mjrRect viewport{0, 0, opt.width, opt.height};
  const std::size_t row_bytes = static_cast<std::size_t>(opt.width) * 3U;
  std::vector<unsigned char> rgb(row_bytes * static_cast<std::size_t>(opt.height));
  std::vector<unsigned char> flipped(rgb.size());

  for (const FrameState & f : frames) {
    const auto t0 = std::chrono::steady_clock::now();
    if (home >= 0) {
      mj_resetDataKeyframe(model.get(), data.get(), home);
    } else {
      mj_resetData(model.get(), data.get());
    }
    qmap.apply(f, data.get());
    mj_forward(model.get(), data.get());
    mjv_updateScene(model.get(), data.get(), &vopt, nullptr, &cam, mjCAT_ALL, scene.get());
    mjr_render(viewport, scene.get(), con.get());
    mjr_readPixels(rgb.data(), nullptr, viewport, con.get());
    for (int y = 0; y < opt.height; ++y) {  // GL rows are bottom-up
      std::memcpy(flipped.data() + static_cast<std::size_t>(y) * row_bytes,
                  rgb.data() + static_cast<std::size_t>(opt.height - 1 - y) * row_bytes, row_bytes);
    }
    const std::string path = opt.out + "/" + f.name + ".png";
    write_png(path, flipped, opt.width, opt.height);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("panda_mobile_render: wrote %s (%dx%d, %.1f ms)\n", path.c_str(), opt.width,
                opt.height, ms);
    if (opt.check) {
      const std::size_t n = distinct_colours(flipped, 64);
      if (n < 16) {
        throw Failure(kExitOutput, "--check: " + path + " has only " + std::to_string(n) +
                                       " distinct colours (a blank or failed render)");
      }
      std::printf("panda_mobile_render: check %s: >= %zu distinct colours\n", f.name.c_str(), n);
    }
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char ** argv)
{
  try {
    return run(argc, argv);
  } catch (const Failure & f) {
    std::fflush(stdout);
    std::fprintf(stderr, "panda_mobile_render: error: %s\n", f.what());
    return f.code;
  } catch (const std::exception & e) {
    std::fflush(stdout);
    std::fprintf(stderr, "panda_mobile_render: error: %s\n", e.what());
    return kExitMujoco;
  }
}
