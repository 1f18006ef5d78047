// The node's default config files, which depend on the layout it is built for
// (OPENRAL_INSTALL_LAYOUT: the source tree's config/ or the package's /etc/openral). They are
// compiled in default_paths.cpp alone, so main.cpp compiles the same in every layout.
#pragma once

namespace openral::hal::app
{

/// The node.yaml read when no --config is given.
extern const char * const kDefaultNodeConfig;
/// The loopback-only Cyclone DDS config used when CYCLONEDDS_URI is unset.
extern const char * const kLoopbackCycloneConfig;
/// The cameras' scene with robosuite's look (scripts/fetch_robosuite_assets.sh), if installed.
extern const char * const kRobosuiteScene;

}  // namespace openral::hal::app
