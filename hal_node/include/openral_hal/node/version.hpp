#pragma once
// What `panda_mobile_hal --version` prints: the node's version and git revision, and the DDS
// library it runs on with the project's patches.

#include <string>

namespace openral::hal
{

/// Two lines, e.g. "panda_mobile_hal 0.1.0 (git 1a2b3c4d5e6f)" and
/// "Cyclone DDS 0.10.5 + 0001-sedp-announce-participant-guid". Not tick-safe.
std::string version_text();

}  // namespace openral::hal
