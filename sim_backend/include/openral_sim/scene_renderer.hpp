#ifndef OPENRAL_SIM__SCENE_RENDERER_HPP_
#define OPENRAL_SIM__SCENE_RENDERER_HPP_

/// @file
/// MuJoCo's offscreen renderer for one model: its own copy of the model (so the camera path's
/// visual quality is its own), its own mjData, mjvScene and mjrContext. It renders a state given
/// as qpos, from a model camera or a free viewpoint, into top-down RGB8 and depth in metres.
/// Construct, use and destroy it on the thread whose GL context (OffscreenGl) is current.
/// Nothing here is tick-safe. MuJoCo stays behind a pimpl.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

struct mjModel_;

namespace openral::sim
{

/// The two settings that dominate a software-GL frame's cost: MuJoCo's defaults (shadow map
/// 4096², 4× multisampling) cost most of a frame whatever its size (figures: docs/cameras.md).
struct RenderQuality
{
  int shadow_size{0};   ///< shadow map side [px]; 0 = no shadows, < 0 = the model's own
  int multisamples{0};  ///< offscreen multisampling; 0 = none, < 0 = the model's own
};

/// A free camera: MuJoCo's orbit parameters around `lookat`.
struct FreeView
{
  std::array<double, 3> lookat{0.0, 0.0, 0.0};  ///< [m], world
  double distance{1.0};                         ///< [m]
  double azimuth{90.0};                         ///< [deg]
  double elevation{-20.0};                      ///< [deg], negative looks down
};

/// Pinhole intrinsics of a MuJoCo camera: square pixels, vertical field of view `fovy`, the
/// principal point at the image centre (as robosuite's get_camera_intrinsic_matrix).
struct Pinhole
{
  double fx{0}, fy{0}, cx{0}, cy{0};  ///< [px]
};
/// @param fovy_deg the MJCF camera's fovy [deg]. Tick-safe (pure arithmetic).
Pinhole pinhole_from_fovy(double fovy_deg, int width, int height) noexcept;

class SceneRenderer
{
public:
  /// Loads `model_path`, applies `quality` and an offscreen buffer of at least
  /// `max_width` x `max_height`, and makes the GL objects in the current context.
  /// @throws hal::ConfigError naming the model, or GlUnavailable if MuJoCo gets no offscreen
  /// framebuffer from the context.
  SceneRenderer(const std::filesystem::path & model_path, int max_width, int max_height,
                const RenderQuality & quality);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer &) = delete;
  SceneRenderer & operator=(const SceneRenderer &) = delete;

  /// @return the id of the model camera `name`. @throws hal::ConfigError if there is none.
  int camera_id(const std::string & name) const;
  /// @return that camera's vertical field of view [deg].
  double camera_fovy_deg(int camera_id) const;
  /// The model this renders (for name → qpos address lookups and keyframes).
  const mjModel_ & model() const noexcept;
  /// @return the number of qpos entries a state has.
  std::size_t qpos_size() const noexcept;

  /// Render the state `qpos` (qpos_size() values) from model camera `camera_id`.
  /// @param rgb    width*height*3 bytes, written row 0 = top
  /// @param depth  width*height floats [m] along the optical axis, row 0 = top; nullptr = none
  void render(const double * qpos, int camera_id, int width, int height, std::uint8_t * rgb,
              float * depth);
  /// The same from a free camera.
  void render(const double * qpos, const FreeView & view, int width, int height, std::uint8_t * rgb,
              float * depth);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace openral::sim

#endif  // OPENRAL_SIM__SCENE_RENDERER_HPP_
