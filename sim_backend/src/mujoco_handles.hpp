#ifndef OPENRAL_SIM__MUJOCO_HANDLES_HPP_
#define OPENRAL_SIM__MUJOCO_HANDLES_HPP_

/// @file
/// Owning handles for MuJoCo objects (no manual mj_delete* pairs) and the checked model load.

#include <mujoco/mujoco.h>

#include <filesystem>
#include <memory>

namespace openral::sim::detail
{

/// Deleters: not tick-safe (teardown).
struct ModelDeleter
{
  void operator()(mjModel * m) const noexcept { mj_deleteModel(m); }
};
struct DataDeleter
{
  void operator()(mjData * d) const noexcept { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

/// Load an MJCF file. @throws hal::ConfigError naming `path` and MuJoCo's own error text for a
/// missing or unparsable file. Not tick-safe (setup).
ModelPtr load_model(const std::filesystem::path & path);

/// @return fresh mjData for `m`. @throws hal::ConfigError if MuJoCo cannot allocate it.
/// Not tick-safe (setup).
DataPtr make_data(const mjModel * m, const std::filesystem::path & path);

}  // namespace openral::sim::detail

#endif  // OPENRAL_SIM__MUJOCO_HANDLES_HPP_
