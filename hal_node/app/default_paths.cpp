#include "default_paths.hpp"

namespace openral::hal::app
{

const char * const kDefaultNodeConfig = OPENRAL_DEFAULT_NODE_CONFIG;
const char * const kLoopbackCycloneConfig = OPENRAL_LOOPBACK_CYCLONE_CONFIG;
const char * const kRobosuiteScene = OPENRAL_ROBOSUITE_SCENE;

}  // namespace openral::hal::app
