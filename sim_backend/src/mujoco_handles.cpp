#include "mujoco_handles.hpp"

#include <array>
#include <string>
#include <system_error>

#include "openral_hal/config_error.hpp"

namespace openral::sim::detail
{

ModelPtr load_model(const std::filesystem::path & path)
{
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw hal::ConfigError("MuJoCo model '" + path.string() +
                           "' (robot description field 'model'): no such file");
  }
  std::array<char, 1024> error{};
  ModelPtr model(mj_loadXML(path.c_str(), nullptr, error.data(), static_cast<int>(error.size())));
  if (!model) {
    throw hal::ConfigError("MuJoCo model '" + path.string() +
                           "' failed to load: " + std::string(error.data()));
  }
  return model;
}

DataPtr make_data(const mjModel * m, const std::filesystem::path & path)
{
  DataPtr data(mj_makeData(m));
  if (!data) {
    throw hal::ConfigError("MuJoCo model '" + path.string() + "': mj_makeData failed");
  }
  return data;
}

}  // namespace openral::sim::detail
