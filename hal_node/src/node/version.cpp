#include "openral_hal/node/version.hpp"

#include "openral_git_revision.hpp"
#include "openral_hal/node/dds_library.hpp"

namespace openral::hal
{

std::string version_text()
{
  return std::string("panda_mobile_hal ") + OPENRAL_VERSION + " (git " + OPENRAL_GIT_REVISION +
         ")\n" + describe(linked_dds_library());
}

}  // namespace openral::hal
