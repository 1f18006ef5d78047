// libFuzzer target: robot-description YAML text -> RobotDescription::parse. The contract: a
// description is loaded, or refused with ConfigError; anything else escaping (a YAML exception,
// a crash, UB) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "openral_hal/config_error.hpp"
#include "openral_hal/robot_description.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const std::string text(reinterpret_cast<const char *>(data), size);
  try {
    (void)openral::hal::RobotDescription::parse(text, OPENRAL_SOURCE_DIR "/config/panda_mobile",
                                                "fuzz");
  } catch (const openral::hal::ConfigError &) {
  }
  return 0;
}
