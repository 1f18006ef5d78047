#ifndef OPENRAL_HAL__NODE__PARTICIPANT_SECURITY_HPP_
#define OPENRAL_HAL__NODE__PARTICIPANT_SECURITY_HPP_

/// @file
/// SROS2 settings (sros2_security.hpp) turned into the participant QoS Cyclone DDS Security reads:
/// the `dds.sec.*` properties naming the three plugins and the enclave's files. Setup code, not
/// tick-safe; throws ConfigError.

#include <string>

#include "openral_hal/node/dds_qos.hpp"
#include "openral_hal/sros2_security.hpp"

namespace openral::hal
{

/// The directory holding libdds_security_{auth,ac,crypto}.so for the libddsc this process runs:
/// Debian's private `libddsc0debian/` next to it, else libddsc's own directory (upstream's
/// install). @throws ConfigError naming the directories searched.
std::string security_plugin_dir();

/// Participant QoS with the `dds.sec.*` properties for `files`. @throws ConfigError.
QosPtr secure_participant_qos(const EnclaveFiles & files);

/// The node's participant QoS from ROS_SECURITY_* and --enclave (default /panda_mobile_hal):
/// nullptr = unsecured. Logs which enclave it runs as, or warns when it runs unsecured.
/// @throws ConfigError naming the variable or the file and why.
QosPtr participant_qos_from_environment(const std::string & enclave_option);

}  // namespace openral::hal

#endif  // OPENRAL_HAL__NODE__PARTICIPANT_SECURITY_HPP_
