// panda_mobile_render: render PNG frames of the panda_mobile MuJoCo scene from robot states.
//
//   panda_mobile_render --model sim_backend/models/panda_mobile.xml
//       --states frames.csv --out out_dir [--width 640 --height 480] [--gl auto|egl|osmesa]
//
// One CSV row per frame (state_csv.hpp); each frame is the home keyframe (or the model's qpos0)
// with the row's state set on it through the backend's own ROS <-> MuJoCo mapping
// (openral_sim/ros_mujoco_state.hpp), and is written to DIR/<name>.png (png_writer.hpp).
//
// GL context (--gl auto): EGL without a surface (Mesa surfaceless), else OSMesa; both are opened
// at run time (openral_sim/offscreen_gl.hpp, the same unit the node's cameras use). Visual
// quality is the model's own unless --shadow-size / --multisamples say otherwise.
//
// Exit codes: 0 ok, 1 bad arguments / input (model, CSV, joint names), 2 no GL context,
// 3 MuJoCo error, 4 output error or a failed --check. On failure the last stderr line says why.

#include <mujoco/mujoco.h>
#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "openral_msgs/joints.hpp"
#include "openral_sim/offscreen_gl.hpp"
#include "openral_sim/ros_mujoco_state.hpp"
#include "openral_sim/scene_renderer.hpp"
#include "png_writer.hpp"
#include "state_csv.hpp"

namespace
{

using openral::sim::tools::StateRow;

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
// Where the CSV's state goes in the model's qpos, by joint name.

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

openral::sim::QposLayout resolve_layout(const mjModel * m, const std::string & object_joint)
{
  openral::sim::QposLayout layout;
  for (std::size_t j = 0; j < layout.qpos.size(); ++j) {
    layout.qpos[j] = joint_qpos(m, openral::joints::kNames[j], {mjJNT_SLIDE, mjJNT_HINGE});
  }
  layout.finger_qpos = {joint_qpos(m, "panda_finger_joint1", {mjJNT_SLIDE}),
                        joint_qpos(m, "panda_finger_joint2", {mjJNT_SLIDE})};
  layout.object_qpos = joint_qpos(m, object_joint.c_str(), {mjJNT_FREE});
  return layout;
}

/// `row`'s state onto `qpos`; the object's quaternion is normalized first.
void apply_state(const openral::sim::QposLayout & layout, const StateRow & row, double * qpos)
{
  std::array<double, 7> object = row.object;
  const double n = std::sqrt(object[3] * object[3] + object[4] * object[4] + object[5] * object[5] +
                             object[6] * object[6]);
  if (!(n > 1e-9)) throw Failure(kExitUsage, "frame '" + row.name + "': object quaternion is zero");
  for (std::size_t i = 3; i < object.size(); ++i) object[i] /= n;
  openral::sim::write_base_and_arm(layout, row.base_pose, row.arm, qpos);
  openral::sim::write_gripper(layout, row.gripper, qpos);
  openral::sim::write_object_pose(layout, object, qpos);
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
  std::vector<double> lookat = {0.78, 0.0, 0.74};
  double distance = 1.35;
  double azimuth = 130.0;    // degrees; 90 = looking along +y, 180 = along -x (from in front)
  double elevation = -18.0;  // degrees; negative = looking down
  std::string object_joint = "kettle_free";
  bool check = false;
};

/// A number CLI11 parses but a camera cannot use: nan, inf.
const CLI::Validator kFinite(
    [](std::string & s) {
      return std::isfinite(std::strtod(s.c_str(), nullptr)) ? std::string()
                                                            : "not a finite number: " + s;
    },
    "FINITE");

/// @return the options, or the exit code when the program is done (--help: 0, bad arguments).
std::optional<Options> parse_args(int argc, char ** argv, int & exit_code)
{
  Options o;
  CLI::App app{"panda_mobile_render: PNG frames of the panda_mobile MuJoCo scene, one per CSV row"};
  app.add_option("--model", o.model, "MJCF file")->required();
  app.add_option("--states", o.states, "CSV of states, one frame a row")->required();
  app.add_option("--out", o.out, "output directory (made if missing)")->required();
  app.add_option("--width", o.width, "image width (default 640)")->check(CLI::Range(16, 8192));
  app.add_option("--height", o.height, "image height (default 480)")->check(CLI::Range(16, 8192));
  app.add_option("--gl", o.gl, "GL context (auto: egl, then osmesa)")
      ->check(CLI::IsMember({"auto", "egl", "osmesa"}));
  app.add_option("--shadow-size", o.quality.shadow_size,
                 "shadow map side, 0 = no shadows (default: the model's)")
      ->check(CLI::Range(0, 16384));
  app.add_option("--multisamples", o.quality.multisamples,
                 "offscreen multisampling, 0 = none (default: the model's)")
      ->check(CLI::Range(0, 16384));
  app.add_option("--camera", o.camera, "render from a camera defined in the model");
  app.add_option("--lookat", o.lookat, "free camera target X,Y,Z [m] (default 0.78,0,0.74)")
      ->delimiter(',')
      ->expected(3)
      ->check(kFinite);
  app.add_option("--distance", o.distance, "free camera distance [m] (default 1.35)")
      ->check(CLI::PositiveNumber & kFinite);
  app.add_option("--azimuth", o.azimuth, "free camera azimuth [deg] (default 130)")->check(kFinite);
  app.add_option("--elevation", o.elevation, "free camera elevation [deg] (default -18)")
      ->check(kFinite);
  app.add_option("--object-joint", o.object_joint,
                 "free joint of the object (default kettle_free)");
  app.add_flag("--check", o.check, "fail (exit 4) if an image has fewer than 16 distinct colours");
  std::string joint_columns;
  for (const char * joint : openral::joints::kNames) joint_columns += std::string(joint) + ",";
  app.footer("CSV columns: name," + joint_columns +
             "\n             obj_x,obj_y,obj_z,obj_qx,obj_qy,obj_qz,obj_qw  (quaternion x,y,z,w)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success & e) {  // --help
    exit_code = app.exit(e);
    return std::nullopt;
  } catch (const CLI::ParseError & e) {
    throw Failure(kExitUsage, std::string(e.what()) + " (see --help)");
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
  int exit_code = 0;
  const std::optional<Options> parsed = parse_args(argc, argv, exit_code);
  if (!parsed) return exit_code;
  const Options & opt = *parsed;
  mju_user_error = on_mujoco_error;
  mju_user_warning = on_mujoco_warning;

  // Input first: a bad CSV or model fails before any GL work.
  std::vector<StateRow> frames;
  try {
    frames = openral::sim::tools::read_state_csv(opt.states);
  } catch (const std::invalid_argument & e) {
    throw Failure(kExitUsage, e.what());
  }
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
  const openral::sim::QposLayout layout = resolve_layout(model, opt.object_joint);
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
  free_view.lookat = {opt.lookat[0], opt.lookat[1], opt.lookat[2]};
  free_view.distance = opt.distance;
  free_view.azimuth = opt.azimuth;
  free_view.elevation = opt.elevation;
  std::vector<unsigned char> rgb(static_cast<std::size_t>(opt.width) *
                                 static_cast<std::size_t>(opt.height) * 3U);

  for (const StateRow & f : frames) {
    const auto t0 = std::chrono::steady_clock::now();
    std::copy(base_qpos, base_qpos + model->nq, qpos.begin());
    apply_state(layout, f, qpos.data());
    if (camera_id >= 0) {
      renderer->render(qpos.data(), camera_id, opt.width, opt.height, rgb.data(), nullptr);
    } else {
      renderer->render(qpos.data(), free_view, opt.width, opt.height, rgb.data(), nullptr);
    }
    const std::string path = opt.out + "/" + f.name + ".png";
    try {
      openral::sim::tools::write_png(path, rgb, opt.width, opt.height);
    } catch (const std::runtime_error & e) {
      throw Failure(kExitOutput, e.what());
    }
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
