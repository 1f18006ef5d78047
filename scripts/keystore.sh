#!/usr/bin/env bash
# Create a DDS Security keystore in SROS2's layout with openssl only (what
# `ros2 security create_keystore` + `create_enclave` + `create_permission` would make):
#
#   public/ca.cert.pem            the one self-signed CA (EC prime256v1), both identity and
#   public/{identity,permissions}_ca.cert.pem -> ca.cert.pem      permissions CA, as SROS2 does
#   private/ca.key.pem, private/{identity,permissions}_ca.key.pem -> ca.key.pem
#   enclaves/governance.xml, enclaves/governance.p7s               S/MIME signed by the CA
#   enclaves/<name>/{cert.pem, key.pem, identity_ca.cert.pem, permissions_ca.cert.pem,
#                    governance.p7s, permissions.xml, permissions.p7s}
#
# Enclaves and what their permissions allow (DDS topic names, `rt/...`):
#   /panda_mobile_hal  the node: reads every command and request topic, writes every output topic
#                      (the per-camera ones as patterns: rt/camera/*/image_raw, ...)
#   /policy            writes every command and request topic (episode reset), reads the outputs
#   /teleop            writes rt/cmd_vel only, reads the outputs
#   /observer          reads the outputs only
# Every enclave may read and write ros_discovery_info (the ROS 2 graph). Governance: no
# unauthenticated participants, join access control, discovery, liveliness and data encrypted
# (and so signed) on every topic, read and write access control on every topic.
#
# Usage: bash scripts/keystore.sh DIR [--namespace NS] [--domains MIN-MAX]
#   --namespace NS  the node runs under /NS: topics become rt/NS/... (default: none)
#   --domains       DDS domain ids the permissions and governance cover (default 0-230)
# Idempotent: an existing CA, governance or enclave directory is kept, so re-running after
# removing one enclave re-creates only that one. KEYSTORE_CERT_DAYS (default 3650) sets the
# validity of new enclave certificates (a negative value makes an expired one, for tests).
set -euo pipefail

usage() { sed -n '2,26p' "$0"; exit "${1:-0}"; }
[[ "${1:-}" == -h || "${1:-}" == --help ]] && usage 0
[[ $# -ge 1 && "$1" != -* ]] || usage 2
KS="$1"; shift
NS=""
DOMAIN_MIN=0
DOMAIN_MAX=230
while [[ $# -gt 0 ]]; do
  case "$1" in
    --namespace) NS="${2#/}"; NS="${NS%/}"; shift 2 ;;
    --domains) DOMAIN_MIN="${2%-*}"; DOMAIN_MAX="${2#*-}"; shift 2 ;;
    -h|--help) usage 0 ;;
    *) echo "keystore.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done
command -v openssl >/dev/null || { echo "keystore.sh: openssl not found (apt-get install openssl)" >&2; exit 1; }
CERT_DAYS="${KEYSTORE_CERT_DAYS:-3650}"
mkdir -p "$KS"/{public,private,enclaves}
KS="$(cd "$KS" && pwd)"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT

# ---- topics (DDS names) -------------------------------------------------------------------------
# From the node's topic table, idl/topics.json.
P="rt/${NS:+$NS/}"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
table() { python3 "$ROOT/idl/cmake/topics.py" --json "$ROOT/idl/topics.json" --names "$1" | sed "s|^|$P|"; }
mapfile -t COMMANDS < <(table commands)
mapfile -t REQUESTS < <(table requests)
mapfile -t OUTPUTS < <(table outputs)
# Per camera (rt/camera/*/image_raw ...): every camera of any robot description, as the node
# renders whichever its node.yaml selects.
mapfile -t CAMERA_OUTPUTS < <(table camera_outputs)
[[ ${#CAMERA_OUTPUTS[@]} -gt 0 ]] && OUTPUTS+=("${CAMERA_OUTPUTS[@]}")
[[ ${#COMMANDS[@]} -gt 0 && ${#REQUESTS[@]} -gt 0 && ${#OUTPUTS[@]} -gt 0 ]] || { echo "keystore.sh: cannot read idl/topics.json" >&2; exit 1; }
GRAPH=("ros_discovery_info")

# ---- CA -----------------------------------------------------------------------------------------
# One CA plays identity and permissions CA, as in SROS2's keystore.
dn_config() {  # $1 = common name; a config file, because a CN like "/policy" holds slashes
  printf '[req]\nprompt = no\ndistinguished_name = dn\n[dn]\nCN = %s\n' "$1"
}
if [[ ! -f "$KS/private/ca.key.pem" ]]; then
  openssl ecparam -name prime256v1 -genkey -noout -out "$KS/private/ca.key.pem"
  chmod 600 "$KS/private/ca.key.pem"
  dn_config "sros2CA" >"$TMP/ca.cnf"
  openssl req -new -x509 -sha256 -days 3650 -config "$TMP/ca.cnf" -key "$KS/private/ca.key.pem" \
    -addext "basicConstraints=critical,CA:TRUE" \
    -out "$KS/public/ca.cert.pem"
  rm -f "$KS/public/identity_ca.cert.pem" "$KS/public/permissions_ca.cert.pem"
fi
for role in identity permissions; do
  [[ -e "$KS/public/${role}_ca.cert.pem" ]] || ln -s ca.cert.pem "$KS/public/${role}_ca.cert.pem"
  [[ -e "$KS/private/${role}_ca.key.pem" ]] || ln -s ca.key.pem "$KS/private/${role}_ca.key.pem"
done

smime_sign() {  # $1 = xml in, $2 = p7s out: signed by the permissions CA, clear text, detached
  openssl smime -sign -text -in "$1" -out "$2" \
    -signer "$KS/public/permissions_ca.cert.pem" -inkey "$KS/private/permissions_ca.key.pem"
}
domains_xml() {
  printf '%s<domains>\n%s  <id_range><min>%d</min><max>%d</max></id_range>\n%s</domains>\n' \
    "$1" "$1" "$DOMAIN_MIN" "$DOMAIN_MAX" "$1"
}

# ---- governance (shared by every enclave) -------------------------------------------------------
if [[ ! -f "$KS/enclaves/governance.p7s" ]]; then
  cat >"$KS/enclaves/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
    xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
$(domains_xml "      ")
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  smime_sign "$KS/enclaves/governance.xml" "$KS/enclaves/governance.p7s"
fi

# ---- enclaves -----------------------------------------------------------------------------------
topics_xml() {  # $1 = publish|subscribe, then topic names
  local kind="$1"; shift
  [[ $# -gt 0 ]] || return 0
  printf '        <%s>\n          <topics>\n' "$kind"
  printf '            <topic>%s</topic>\n' "$@"
  printf '          </topics>\n        </%s>\n' "$kind"
}

# create_enclave NAME "PUBLISH TOPICS" "SUBSCRIBE TOPICS"
create_enclave() {
  local name="$1" dir="$KS/enclaves${1}"
  local -a pub sub
  read -r -a pub <<<"$2"
  read -r -a sub <<<"$3"
  [[ -d "$dir" ]] && return 0
  mkdir -p "$dir"
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem"
  chmod 600 "$dir/key.pem"
  dn_config "$name" >"$TMP/enclave.cnf"
  openssl req -new -sha256 -config "$TMP/enclave.cnf" -key "$dir/key.pem" -out "$TMP/enclave.csr"
  printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$TMP/enclave.ext"
  openssl x509 -req -sha256 -days "$CERT_DAYS" -in "$TMP/enclave.csr" -extfile "$TMP/enclave.ext" \
    -CA "$KS/public/identity_ca.cert.pem" -CAkey "$KS/private/identity_ca.key.pem" \
    -out "$dir/cert.pem" 2>/dev/null
  local up; up="$(realpath --relative-to="$dir" "$KS")"
  ln -s "$up/public/identity_ca.cert.pem" "$dir/identity_ca.cert.pem"
  ln -s "$up/public/permissions_ca.cert.pem" "$dir/permissions_ca.cert.pem"
  ln -s "$up/enclaves/governance.p7s" "$dir/governance.p7s"
  cat >"$dir/permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
    xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="${name}">
      <subject_name>CN=${name}</subject_name>
      <validity>
        <not_before>$(date -u +%Y-%m-%dT%H:%M:%S)</not_before>
        <not_after>$(date -u -d '+10 years' +%Y-%m-%dT%H:%M:%S)</not_after>
      </validity>
      <allow_rule>
$(domains_xml "        ")
$(topics_xml publish "${pub[@]}" "${GRAPH[@]}")
$(topics_xml subscribe "${sub[@]}" "${GRAPH[@]}")
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  smime_sign "$dir/permissions.xml" "$dir/permissions.p7s"
}

create_enclave /panda_mobile_hal "${OUTPUTS[*]}" "${COMMANDS[*]} ${REQUESTS[*]}"
create_enclave /policy "${COMMANDS[*]} ${REQUESTS[*]}" "${OUTPUTS[*]}"
create_enclave /teleop "${P}cmd_vel" "${OUTPUTS[*]}"
create_enclave /observer "" "${OUTPUTS[*]}"
echo "keystore.sh: keystore in $KS (enclaves: $(cd "$KS/enclaves" && find . -name cert.pem -printf '%h ' | sed 's|\./|/|g'))"
