// panda_mobile_render: render PNG frames of the panda_mobile MuJoCo scene from joint states.
//
//   panda_mobile_render --model sim_backend/models/panda_mobile.xml
//       --states frames.csv --out out_dir [--width 640 --height 480] [--gl auto|egl|osmesa]
//
// One CSV row per frame (header row first; columns are found by name, extra columns are
// ignored):
//   name,base_x,base_y,base_yaw,panda_joint1..panda_joint7,panda_gripper,
//   obj_x,obj_y,obj_z,obj_qx,obj_qy,obj_qz,obj_qw
// `name` is the output file stem (DIR/<name>.png), `panda_gripper` the finger opening [m]
// (each finger gets half), obj_* the pose of the graspable body's free joint with the
// quaternion in ROS order (x, y, z, w).
//
// GL context (--gl auto): EGL without a surface (Mesa surfaceless), else OSMesa; both are opened
// at run time (openral_sim/offscreen_gl.hpp, the same unit the node's cameras use). Visual
// quality is the model's own unless --shadow-size / --multisamples say otherwise.
//
// Exit codes: 0 ok, 1 bad arguments / input (model, CSV, joint names), 2 no GL context,
// 3 MuJoCo error, 4 output error or a failed --check. On failure the last stderr line says why.

#include <mujoco/mujoco.h>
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

#include "openral_sim/offscreen_gl.hpp"
#include "openral_sim/scene_renderer.hpp"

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
  void apply(const FrameState & f, double * qpos) const
  {
    for (std::size_t j = 0; j < joints.size(); ++j) qpos[joints[j]] = f.joints[j];
    qpos[finger1] = 0.5 * f.gripper;
    qpos[finger2] = 0.5 * f.gripper;
    const auto & o = f.object;
    const double n = std::sqrt(o[3] * o[3] + o[4] * o[4] + o[5] * o[5] + o[6] * o[6]);
    if (!(n > 1e-9)) throw Failure(kExitUsage, "frame '" + f.name + "': object quaternion is zero");
    qpos[object + 0] = o[0];
    qpos[object + 1] = o[1];
    qpos[object + 2] = o[2];
    qpos[object + 3] = o[6] / n;  // MuJoCo: w x y z
    qpos[object + 4] = o[3] / n;
    qpos[object + 5] = o[4] / n;
    qpos[object + 6] = o[5] / n;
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
  openral::sim::RenderQuality quality{-1, -1};  // -1: the model's own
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
    "  --gl auto|egl|osmesa       GL context (auto: egl, then osmesa)\n"
    "  --shadow-size N            shadow map side, 0 = no shadows (default: the model's)\n"
    "  --multisamples N           offscreen multisampling, 0 = none (default: the model's)\n"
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
      if (o.gl != "auto" && o.gl != "egl" && o.gl != "osmesa") {
        throw Failure(kExitUsage, "--gl must be auto, egl or osmesa (got '" + o.gl + "')");
      }
    } else if (a == "--shadow-size" || a == "--multisamples") {
      const double v = parse_double(a, value());
      if (v < 0 || v > 16384 || v != std::floor(v))
        throw Failure(kExitUsage, a + " must be an integer in [0, 16384]");
      (a == "--shadow-size" ? o.quality.shadow_size : o.quality.multisamples) = static_cast<int>(v);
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
  struct stat st
  {
  };
  if (::stat(opt.model.c_str(), &st) != 0) {
    throw Failure(kExitUsage,
                  "model file not found: " + opt.model + " (" + std::strerror(errno) + ")");
  }
  if (::stat(opt.out.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    if (::mkdir(opt.out.c_str(), 0755) != 0) {
      throw Failure(kExitOutput,
                    "cannot create output directory " + opt.out + ": " + std::strerror(errno));
    }
  }
  const auto t_gl = std::chrono::steady_clock::now();
  std::unique_ptr<openral::sim::OffscreenGl> gl;
  std::unique_ptr<openral::sim::SceneRenderer> renderer;
  try {
    gl = openral::sim::make_offscreen_gl(opt.gl, opt.width, opt.height);
    renderer = std::make_unique<openral::sim::SceneRenderer>(opt.model, opt.width, opt.height,
                                                             opt.quality);
  } catch (const openral::sim::GlUnavailable & e) {
    throw Failure(kExitNoGl, e.what());
  } catch (const openral::hal::ConfigError & e) {
    throw Failure(kExitUsage, e.what());
  }
  const mjModel * model = &renderer->model();
  const QposMap qmap(model, opt.object_joint);
  int camera_id = -1;
  if (!opt.camera.empty()) {
    camera_id = mj_name2id(model, mjOBJ_CAMERA, opt.camera.c_str());
    if (camera_id < 0) throw Failure(kExitUsage, "model has no camera named '" + opt.camera + "'");
  }
  // Every frame starts from the home keyframe (or the model's qpos0) and sets the CSV's joints.
  const int home = mj_name2id(model, mjOBJ_KEY, "home");
  const double * base_qpos = home >= 0 ? model->key_qpos + home * model->nq : model->qpos0;
  std::vector<double> qpos(base_qpos, base_qpos + model->nq);
  const double setup_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_gl).count();
  std::printf("panda_mobile_render: %s (setup %.0f ms)\n", gl->describe().c_str(), setup_ms);

  openral::sim::FreeView free_view;
  free_view.lookat = opt.lookat;
  free_view.distance = opt.distance;
  free_view.azimuth = opt.azimuth;
  free_view.elevation = opt.elevation;
  std::vector<unsigned char> rgb(static_cast<std::size_t>(opt.width) *
                                 static_cast<std::size_t>(opt.height) * 3U);

  for (const FrameState & f : frames) {
    const auto t0 = std::chrono::steady_clock::now();
    std::copy(base_qpos, base_qpos + model->nq, qpos.begin());
    qmap.apply(f, qpos.data());
    if (camera_id >= 0) {
      renderer->render(qpos.data(), camera_id, opt.width, opt.height, rgb.data(), nullptr);
    } else {
      renderer->render(qpos.data(), free_view, opt.width, opt.height, rgb.data(), nullptr);
    }
    const std::string path = opt.out + "/" + f.name + ".png";
    write_png(path, rgb, opt.width, opt.height);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("panda_mobile_render: wrote %s (%dx%d, %.1f ms)\n", path.c_str(), opt.width,
                opt.height, ms);
    if (opt.check) {
      const std::size_t n = distinct_colours(rgb, 64);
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
