#pragma once
// Which Cyclone DDS the node is linked with, and which of the project's fixes it carries
// (third_party/cyclonedds/patches/, docs/ros2.md "The DDS library").

#include <string>
#include <vector>

namespace openral::hal
{

struct DdsLibrary
{
  std::string version;               ///< Cyclone's DDS_VERSION, e.g. "0.10.5"
  std::vector<std::string> patches;  ///< the project's patches applied to it (bundled build only)
  bool type_discovery{false};        ///< built with XTypes type discovery (TypeLookup service)
};

/// The library this binary was built against. Not tick-safe (allocates); call at start.
DdsLibrary linked_dds_library();

/// One line per fix of the project's that `lib` lacks, naming what goes wrong without it; empty
/// for the bundled build. Not tick-safe.
std::vector<std::string> missing_dds_fixes(const DdsLibrary & lib);

/// "Cyclone DDS 0.10.5 + 0001-sedp-announce-participant-guid" (for the banner and --version).
std::string describe(const DdsLibrary & lib);

}  // namespace openral::hal
