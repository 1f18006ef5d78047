#ifndef OPENRAL_SIM__OFFSCREEN_GL_HPP_
#define OPENRAL_SIM__OFFSCREEN_GL_HPP_

/// @file
/// A headless OpenGL context for MuJoCo's offscreen renderer: EGL without a surface (Mesa's
/// surfaceless platform, or a GPU driver) or OSMesa (Mesa's software rasteriser). Both
/// libraries are opened at run time, so a binary that links this needs neither to start, and a
/// machine without GL fails with a message instead of a loader error.
///
/// A GL context is current on one thread: create it on the thread that renders, and render only
/// there. Nothing here is tick-safe.

#include <memory>
#include <string>

#include "openral_hal/config_error.hpp"

namespace openral::sim
{

/// No GL context of the kinds asked for could be made (the node exits 2 on it, as on any
/// configuration error; the message lists what each back end said).
class GlUnavailable : public hal::ConfigError
{
public:
  using hal::ConfigError::ConfigError;
};

class OffscreenGl
{
public:
  OffscreenGl() = default;
  OffscreenGl(const OffscreenGl &) = delete;
  OffscreenGl & operator=(const OffscreenGl &) = delete;
  virtual ~OffscreenGl() = default;

  /// "egl" or "osmesa".
  virtual const char * name() const noexcept = 0;
  /// The back end with GL_RENDERER and GL_VERSION of the (current) context, for the log.
  std::string describe() const;

protected:
  virtual void * proc(const char * function) const = 0;
};

/// Makes a context current on the calling thread. `which`: "egl", "osmesa", or "auto" (EGL,
/// then OSMesa); "" reads MUJOCO_GL (as dm_control and robosuite do) and falls back to "auto".
/// `width` x `height`: the largest image it will render (OSMesa's client buffer).
/// @throws GlUnavailable listing every back end's failure; hal::ConfigError for an unknown
/// `which`. Not tick-safe.
std::unique_ptr<OffscreenGl> make_offscreen_gl(std::string which, int width, int height);

}  // namespace openral::sim

#endif  // OPENRAL_SIM__OFFSCREEN_GL_HPP_
