#!/usr/bin/env bash
# Makes what DDS Security needs for hopnav's participants (node.security):
# a CA (identity and permissions CA in one), one identity per NAME signed by
# it, a governance document that protects domains 0-232 (no unauthenticated
# participant; discovery, liveliness, every topic's metadata and data
# encrypted) and a permissions document that grants each identity every
# rt/ topic on those domains, both S/MIME-signed by the CA. Then prints the
# "security" block of each identity's node configuration.
#   bash scripts/dds-security.sh OUT_DIR [NAME...]      (default NAME: hopnav)
# A real fleet keeps the CA's key offline and issues narrower grants (one
# vehicle's namespace each); this is the mechanism, not a key-management policy.
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: dds-security.sh OUT_DIR [NAME...]" >&2
  exit 2
fi
OUT="$1"
shift
NAMES=("$@")
[ ${#NAMES[@]} -eq 0 ] && NAMES=(hopnav)
for n in "${NAMES[@]}"; do
  [[ "$n" =~ ^[A-Za-z0-9_.-]+$ ]] || { echo "dds-security.sh: name '$n' must be [A-Za-z0-9_.-]" >&2; exit 2; }
done
command -v openssl > /dev/null || { echo "dds-security.sh: openssl is needed (bash scripts/setup.sh)" >&2; exit 1; }
mkdir -p "$OUT"
cd "$OUT"
DAYS=3650
# Validity of the grants in the permissions document, in its own format.
NOT_BEFORE=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)
NOT_AFTER=$(date -u -d "+$DAYS days" +%Y-%m-%dT%H:%M:%S)

# ECDSA P-256: what the PKI-DH plugin signs its handshake with.
if [ ! -f ca.pem ]; then
  openssl ecparam -name prime256v1 -genkey -noout -out ca.key 2> /dev/null
  # No keyUsage restriction: the CA also S/MIME-signs the two documents,
  # which a keyCertSign-only CA cannot ("unsuitable certificate purpose").
  openssl req -x509 -new -key ca.key -sha256 -days "$DAYS" -subj "/O=hopnav/CN=hopnav DDS CA" -out ca.pem
fi

grants=""
for n in "${NAMES[@]}"; do
  if [ ! -f "$n.pem" ]; then
    openssl ecparam -name prime256v1 -genkey -noout -out "$n.key" 2> /dev/null
    openssl req -new -key "$n.key" -sha256 -subj "/O=hopnav/CN=$n" -out "$n.csr"
    openssl x509 -req -in "$n.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -sha256 -days "$DAYS" \
      -out "$n.pem" 2> /dev/null
    rm -f "$n.csr"
  fi
  chmod 600 "$n.key"
  subject=$(openssl x509 -in "$n.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  grants+="    <grant name=\"$n\">
      <subject_name>$subject</subject_name>
      <validity><not_before>$NOT_BEFORE</not_before><not_after>$NOT_AFTER</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish><topics><topic>rt/*</topic></topics></publish>
        <subscribe><topics><topic>rt/*</topic></topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
"
done
chmod 600 ca.key

cat > governance.xml <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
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
XML

cat > permissions.xml <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
$grants  </permissions>
</dds>
XML

for doc in governance permissions; do
  openssl smime -sign -in "$doc.xml" -text -out "$doc.p7s" -signer ca.pem -inkey ca.key
done

dir=$(pwd)
for n in "${NAMES[@]}"; do
  cat <<JSON
"security": {"enabled": true, "identity_ca": "$dir/ca.pem", "identity_certificate": "$dir/$n.pem",
             "private_key": "$dir/$n.key", "permissions_ca": "$dir/ca.pem",
             "governance": "$dir/governance.p7s", "permissions": "$dir/permissions.p7s"}
JSON
done
