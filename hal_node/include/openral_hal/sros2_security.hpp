#ifndef OPENRAL_HAL__SROS2_SECURITY_HPP_
#define OPENRAL_HAL__SROS2_SECURITY_HPP_

/// @file
/// ROS 2's security conventions (SROS2) without DDS: the ROS_SECURITY_* variables, the keystore
/// layout, and a check of an enclave's six files before a participant is built from them.
/// Everything here is configuration code (not tick-safe): it throws ConfigError with a message
/// that names the variable or the file and the reason.

#include <ctime>
#include <optional>
#include <string>

namespace openral::hal
{

enum class SecurityStrategy
{
  kPermissive,  ///< security files missing: run unsecured, with a warning
  kEnforce,     ///< security files missing: refuse to start
};

/// What ROS_SECURITY_ENABLE / _STRATEGY / _KEYSTORE / _ENCLAVE_OVERRIDE and --enclave ask for.
struct SecuritySettings
{
  bool enabled{false};
  SecurityStrategy strategy{SecurityStrategy::kPermissive};
  std::string keystore;  ///< ROS_SECURITY_KEYSTORE, may be empty
  std::string enclave;   ///< absolute enclave name, e.g. "/panda_mobile_hal"

  /// Read the variables. The enclave is ROS_SECURITY_ENCLAVE_OVERRIDE if set, else
  /// `enclave_option` (--enclave), else `default_enclave`, as rcl resolves it.
  /// ROS_SECURITY_ENABLE must be "true", "false" or unset and ROS_SECURITY_STRATEGY "Enforce",
  /// "Permissive" or unset: anything else is refused rather than silently read as "off".
  /// @throws ConfigError naming the variable.
  static SecuritySettings from_environment(const std::string & enclave_option,
                                           const std::string & default_enclave);
};

/// The files of one enclave, as absolute paths (SROS2: <keystore>/enclaves/<name>/...).
struct EnclaveFiles
{
  std::string identity_ca;     ///< identity_ca.cert.pem
  std::string certificate;     ///< cert.pem
  std::string private_key;     ///< key.pem
  std::string permissions_ca;  ///< permissions_ca.cert.pem
  std::string governance;      ///< governance.p7s
  std::string permissions;     ///< permissions.p7s

  /// The six paths of `enclave` in `keystore` (no file is touched).
  static EnclaveFiles in_keystore(const std::string & keystore, const std::string & enclave);
};

/// The enclave to run with, checked; std::nullopt = run unsecured.
/// Disabled → nullopt. Enabled and the keystore, the enclave directory or one of its files is
/// missing: Enforce throws, Permissive returns nullopt and sets `warning`. Files present are
/// always checked (a broken file is an error under both strategies, as a participant built from
/// it would fail): certificates parse and are valid at `now`, cert.pem is signed by the identity
/// CA, key.pem is cert.pem's key, both S/MIME documents verify (not tampered) and are signed by
/// the permissions CA, and the permissions' validity covers `now`.
/// @throws ConfigError "security: <file>: <reason>".
std::optional<EnclaveFiles> checked_enclave(const SecuritySettings & settings,
                                            std::string & warning, std::time_t now);

}  // namespace openral::hal

#endif  // OPENRAL_HAL__SROS2_SECURITY_HPP_
