"""ROS 2's security variables (SROS2) for a Cyclone DDS participant of the Python client.

The same rules as the node (hal_node/src/sros2_security.cpp): ROS_SECURITY_ENABLE=true turns
DDS Security on; the enclave is ROS_SECURITY_ENCLAVE_OVERRIDE, else the caller's enclave; its
files are <ROS_SECURITY_KEYSTORE>/enclaves/<enclave>/...; a missing keystore or file stops an
Enforce participant and leaves a Permissive one unsecured with a warning. The files' contents
are checked by Cyclone's plugins when the participant is created (the node checks them itself
to name the broken file).
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

from cyclonedds.core import Policy, Qos

FILES = {
    "dds.sec.auth.identity_ca": "identity_ca.cert.pem",
    "dds.sec.auth.identity_certificate": "cert.pem",
    "dds.sec.auth.private_key": "key.pem",
    "dds.sec.access.permissions_ca": "permissions_ca.cert.pem",
    "dds.sec.access.governance": "governance.p7s",
    "dds.sec.access.permissions": "permissions.p7s",
}
PLUGINS = {  # property prefix -> (library, init, finalize)
    "dds.sec.auth": ("libdds_security_auth.so", "init_authentication", "finalize_authentication"),
    "dds.sec.access": ("libdds_security_ac.so", "init_access_control", "finalize_access_control"),
    "dds.sec.crypto": ("libdds_security_crypto.so", "init_crypto", "finalize_crypto"),
}


class SecurityConfigError(RuntimeError):
    """A ROS_SECURITY_* setting or keystore file that makes a secure participant impossible."""


def _variable(name: str, allowed: tuple) -> str:
    value = os.environ.get(name, "")
    if value not in allowed:
        raise SecurityConfigError(f"{name}={value!r}: expected one of {', '.join(a for a in allowed if a)}")
    return value


def enclave_dir(keystore: str, enclave: str) -> Path:
    if not re.fullmatch(r"/([A-Za-z0-9_]+(/[A-Za-z0-9_]+)*)?", enclave):
        raise SecurityConfigError(f"enclave {enclave!r} is not an absolute ROS name (e.g. /policy)")
    return Path(keystore).resolve() / "enclaves" / enclave.lstrip("/")


def plugin_dir() -> Path:
    """Where libdds_security_*.so are for the libddsc this process loaded (Debian keeps them in
    the private libddsc0debian/ next to it; upstream installs them beside libddsc)."""
    libs = {Path(line.split()[-1]) for line in Path("/proc/self/maps").read_text().splitlines()
            if "/libddsc.so" in line}
    searched = []
    for lib in libs:
        for d in (lib.resolve().parent / "libddsc0debian", lib.resolve().parent):
            if all((d / lib_name).exists() for lib_name, _, _ in PLUGINS.values()):
                return d
            searched.append(str(d))
    raise SecurityConfigError(f"DDS Security plugins not found in {searched or 'any loaded libddsc directory'}")


def security_env(keystore, strategy: str = "Enforce") -> dict[str, str]:
    """The ROS_SECURITY_* variables that turn SROS2 security on with `keystore` (Enforce or Permissive)."""
    return {"ROS_SECURITY_ENABLE": "true", "ROS_SECURITY_STRATEGY": strategy, "ROS_SECURITY_KEYSTORE": str(keystore)}


def participant_qos(default_enclave: str) -> Qos | None:
    """Participant QoS with the dds.sec.* properties, or None to run unsecured."""
    enabled = _variable("ROS_SECURITY_ENABLE", ("", "true", "false")) == "true"
    enforce = _variable("ROS_SECURITY_STRATEGY", ("", "Enforce", "Permissive")) == "Enforce"
    if not enabled:
        return None
    enclave = os.environ.get("ROS_SECURITY_ENCLAVE_OVERRIDE") or default_enclave
    keystore = os.environ.get("ROS_SECURITY_KEYSTORE", "")
    problem = None
    if not keystore:
        problem = "ROS_SECURITY_KEYSTORE is not set"
    else:
        d = enclave_dir(keystore, enclave)
        missing = [str(d / f) for f in FILES.values() if not (d / f).exists()]
        problem = f"{missing[0]}: missing" if missing else None
    if problem:
        if enforce:
            raise SecurityConfigError(f"security: {problem} (ROS_SECURITY_STRATEGY=Enforce)")
        print(f"[hal_client] WARNING security: {problem}: running WITHOUT DDS Security "
              "(ROS_SECURITY_STRATEGY=Permissive)", file=sys.stderr, flush=True)
        return None
    plugins = plugin_dir()
    props = []
    for prefix, (lib, init, fini) in PLUGINS.items():
        props += [(f"{prefix}.library.path", str(plugins / lib)), (f"{prefix}.library.init", init),
                  (f"{prefix}.library.finalize", fini)]
    props += [(key, f"file:{d / name}") for key, name in FILES.items()]
    return Qos(*[Policy.Property(key, value) for key, value in props])
