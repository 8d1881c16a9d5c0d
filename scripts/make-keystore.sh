#!/usr/bin/env bash
# Makes a DDS Security keystore for sonopath's two nodes, in the layout SROS2 (ROS 2's security tooling) uses,
# with openssl alone (docs/deployment.md, "Security"):
#
#   DIR/public/identity_ca.cert.pem     the identity CA: it signs each node's certificate
#   DIR/public/permissions_ca.cert.pem  the permissions CA: it signs the governance and permissions documents
#   DIR/private/*.key.pem               both CAs' keys (move them off the robot once the keystore is made)
#   DIR/enclaves/governance.xml, .p7s   the domain's rules: authentication, access control and encryption
#   DIR/enclaves/<enclave>/             per node: cert.pem, key.pem, permissions.xml, permissions.p7s and
#                                       copies of the two CA certificates and the signed governance
#
# Enclaves: /sonopath/camera (publishes trajectories, tf and probe poses; reads joint states, status, the
# simulator's world and the Azure Kinect driver's topics) and /sonopath/control (publishes joint states,
# status and the simulator's world; reads trajectories). More with --enclave NAME=ROLE, ROLE one of camera,
# control, observer (reads status, tf and probe poses, as rviz2 or `ros2 topic echo` would; publishes only
# what a ROS 2 node announces) or driver (publishes the Azure Kinect ROS 2 driver's topics).
#
# Usage: scripts/make-keystore.sh DIR [--domain N] [--days N] [--enclave NAME=ROLE]... [--renew NAME=ROLE]
#   --domain N   the DDS domain the permissions grant (default 0, or with --renew the keystore's; ROS_DOMAIN_ID)
#   --days N     how long certificates and permissions are valid (default 365)
#   --renew      in an existing keystore, a new key, certificate and permissions for one enclave, signed by
#                the same CAs (key rotation); the other enclaves are left as they are
set -euo pipefail

die() { echo "make-keystore.sh: $*" >&2; exit 2; }

[[ $# -ge 1 ]] || die "usage: scripts/make-keystore.sh DIR [--domain N] [--days N] [--enclave NAME=ROLE]... [--renew NAME=ROLE]"
dir=$1
shift
domain=""
days=365
enclaves=("/sonopath/camera=camera" "/sonopath/control=control")
renew=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --domain) domain=${2:?--domain needs a number}; shift 2 ;;
    --days) days=${2:?--days needs a number}; shift 2 ;;
    --enclave) enclaves+=("${2:?--enclave needs NAME=ROLE}"); shift 2 ;;
    --renew) renew=${2:?--renew needs NAME=ROLE}; shift 2 ;;
    *) die "unknown option '$1'" ;;
  esac
done
# A renewal keeps the keystore's domain unless told otherwise.
if [[ -z $domain && -n $renew && -f $dir/enclaves/governance.xml ]]; then
  domain=$(sed -n 's:.*<id>\([0-9]*\)</id>.*:\1:p' "$dir/enclaves/governance.xml" | head -n 1)
fi
domain=${domain:-0}
[[ $domain =~ ^[0-9]+$ && $domain -le 232 ]] || die "--domain '$domain': expected 0 to 232"
[[ $days =~ ^[0-9]+$ && $days -ge 1 ]] || die "--days '$days': expected a whole number of days"
command -v openssl >/dev/null || die "openssl is not installed (scripts/install-deps.sh)"

# Each node's topics, as DDS names (ROS 2's "rt/" prefix), by role.
grants() {
  local role=$1
  case $role in
    camera)
      publish=(rt/sonopath/trajectory rt/sonopath/probe_poses rt/tf)
      subscribe=(rt/joint_states rt/sonopath/status rt/sonopath/sim/world "rt/*depth/image_raw"
        "rt/*depth/camera_info" "rt/*body_tracking_data") ;;
    control)
      publish=(rt/joint_states rt/sonopath/status rt/sonopath/sim/world)
      subscribe=(rt/sonopath/trajectory) ;;
    observer)
      publish=(ros_discovery_info rt/rosout rt/parameter_events)
      subscribe=(ros_discovery_info rt/sonopath/status rt/tf rt/sonopath/probe_poses) ;;
    driver)
      publish=("rt/*depth/image_raw" "rt/*depth/camera_info" "rt/*body_tracking_data" rt/tf_static
        ros_discovery_info rt/rosout rt/parameter_events)
      subscribe=(ros_discovery_info) ;;
    *) die "unknown role '$role' (camera, control, observer, driver)" ;;
  esac
}

topics_xml() {
  local t
  for t in "$@"; do printf '            <topic>%s</topic>\n' "$t"; done
}

# A self-signed CA: key and certificate.
make_ca() {
  local name=$1 cn=$2
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/private/$name.key.pem"
  openssl req -new -x509 -sha256 -days "$days" -key "$dir/private/$name.key.pem" \
    -subj "/CN=$cn" -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" -out "$dir/public/$name.cert.pem"
  chmod 600 "$dir/private/$name.key.pem"
}

# An S/MIME signature by the permissions CA, as DDS Security reads governance and permissions documents.
sign() {
  openssl smime -sign -text -in "$1" -out "$2" -signer "$dir/public/permissions_ca.cert.pem" \
    -inkey "$dir/private/permissions_ca.key.pem"
}

check_enclave() {
  local name=${1%%=*} role=${1#*=}
  [[ $name == /* && $name != */ && $name != *[!A-Za-z0-9_/]* ]] ||
    die "enclave '$name': expected an absolute ROS 2 name such as /sonopath/camera"
  grants "$role"
}

make_enclave() {
  local name=${1%%=*} role=${1#*=}
  grants "$role"
  local e="$dir/enclaves${name}"
  mkdir -p "$e"
  # The certificate's subject is the enclave's name, as SROS2 gives it (a config file: the name has slashes).
  local cnf
  cnf=$(mktemp)
  printf '[req]\ndistinguished_name = dn\nprompt = no\n[dn]\nCN = %s\n' "$name" >"$cnf"
  openssl ecparam -name prime256v1 -genkey -noout -out "$e/key.pem"
  chmod 600 "$e/key.pem"
  openssl req -new -sha256 -key "$e/key.pem" -config "$cnf" -out "$e/cert.csr"
  printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$cnf"
  openssl x509 -req -sha256 -days "$days" -in "$e/cert.csr" -CA "$dir/public/identity_ca.cert.pem" \
    -CAkey "$dir/private/identity_ca.key.pem" -set_serial "0x$(openssl rand -hex 16)" -extfile "$cnf" \
    -out "$e/cert.pem" 2>/dev/null
  rm -f "$cnf" "$e/cert.csr"
  cp "$dir/public/identity_ca.cert.pem" "$dir/public/permissions_ca.cert.pem" "$dir/enclaves/governance.p7s" "$e/"
  local from to
  from=$(date -u +%Y-%m-%dT%H:%M:%S)
  to=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
  cat >"$e/permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
    xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name</subject_name>
      <validity>
        <not_before>$from</not_before>
        <not_after>$to</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id>$domain</id>
        </domains>
        <publish>
          <topics>
$(topics_xml "${publish[@]}")
          </topics>
        </publish>
        <subscribe>
          <topics>
$(topics_xml "${subscribe[@]}")
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  sign "$e/permissions.xml" "$e/permissions.p7s"
  echo "make-keystore.sh: enclave $name ($role) in $e"
}

# Every enclave checked before anything is made: a bad one leaves no half-made keystore.
for e in "${enclaves[@]}" ${renew:+"$renew"}; do check_enclave "$e"; done

if [[ -n $renew ]]; then
  [[ -f $dir/private/identity_ca.key.pem && -f $dir/private/permissions_ca.key.pem ]] ||
    die "--renew: $dir has no CA keys (private/identity_ca.key.pem, private/permissions_ca.key.pem)"
  make_enclave "$renew"
  exit 0
fi

[[ ! -e $dir/enclaves ]] || die "$dir already holds a keystore (enclaves/); --renew NAME=ROLE rotates one node's key"
mkdir -p "$dir/public" "$dir/private" "$dir/enclaves"
chmod 700 "$dir/private"
make_ca identity_ca "sonopath identity CA"
make_ca permissions_ca "sonopath permissions CA"

# The domain's rules: no unauthenticated participant, joining and every topic under access control,
# discovery, liveliness and data encrypted, every message signed.
cat >"$dir/enclaves/governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
    xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id>$domain</id>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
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
XML
sign "$dir/enclaves/governance.xml" "$dir/enclaves/governance.p7s"
for e in "${enclaves[@]}"; do make_enclave "$e"; done
