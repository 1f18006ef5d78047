#include "openral_hal/node/dds_library.hpp"

#include <dds/features.h>
#include <dds/version.h>

#include <algorithm>
#include <sstream>

#ifndef OPENRAL_CYCLONEDDS_PATCHES
#define OPENRAL_CYCLONEDDS_PATCHES ""
#endif

namespace openral::hal
{

namespace
{

constexpr const char * kParticipantGuidPatch = "0001-sedp-announce-participant-guid";

std::vector<std::string> split(const std::string & list, char sep)
{
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, sep);) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace

DdsLibrary linked_dds_library()
{
  DdsLibrary lib;
  lib.version = DDS_VERSION;
  lib.patches = split(OPENRAL_CYCLONEDDS_PATCHES, ',');
#ifdef DDS_HAS_TYPE_DISCOVERY
  lib.type_discovery = true;
#endif
  return lib;
}

std::vector<std::string> missing_dds_fixes(const DdsLibrary & lib)
{
  std::vector<std::string> missing;
  if (std::find(lib.patches.begin(), lib.patches.end(), kParticipantGuidPatch) ==
      lib.patches.end()) {
    missing.emplace_back("endpoints carry no PID_PARTICIPANT_GUID (patch " +
                         std::string(kParticipantGuidPatch) +
                         "): ROS 2 Kilted names this node's endpoints _CREATED_BY_BARE_DDS_APP_");
  }
  if (lib.type_discovery) {
    missing.emplace_back(
        "built with type discovery (the bundled build has ENABLE_TYPE_DISCOVERY=OFF): Fast DDS 3 "
        "TypeLookup replies with int8/uint8 members crash Cyclone 0.10 in a graph of several "
        "Kilted nodes");
  }
  return missing;
}

std::string describe(const DdsLibrary & lib)
{
  std::string out = "Cyclone DDS " + lib.version;
  for (const std::string & p : lib.patches) out += " + " + p;
  if (lib.patches.empty()) out += " (system build, unpatched)";
  return out;
}

}  // namespace openral::hal
