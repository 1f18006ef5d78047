// libFuzzer target: node.yaml text -> NodeConfig::load + validate (the loader reads a file: the
// input is written to one in the working directory). Loaded or ConfigError; anything else is a
// finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "openral_hal/config_error.hpp"
#include "openral_hal/node/node_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  static const std::string path = "fuzz_node_config." + std::to_string(getpid()) + ".yaml";
  std::FILE * f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    openral::hal::NodeConfig c = openral::hal::NodeConfig::load(path);
    c.validate();
    (void)c.period_ns();
  } catch (const openral::hal::ConfigError &) {
  }
  return 0;
}
