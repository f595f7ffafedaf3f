#!/bin/sh
# make-test-pki.sh OUTDIR [--namespace NS] [--days N]
#
# A complete, throw-away DDS Security PKI for trying insd's secure DDS sink and for the tests:
#
#   OUTDIR/identity_ca.pem, permissions_ca.pem        trust anchors every node is given
#   OUTDIR/governance.xml, governance.p7s             domain rules, signed by the permissions CA
#   OUTDIR/<who>_cert.pem, <who>_key.pem              identity of each node, signed by the identity CA
#   OUTDIR/<who>_permissions.xml, .p7s                what each node may do, signed by the permissions CA
#   OUTDIR/ca/                                        the CA private keys (keep OFF any vehicle)
#   OUTDIR/other-ca/                                  a second, unrelated CA and an "intruder" it vouches for
#
# <who>:
#   insd        publishes rt/NS/* only, subscribes to nothing
#   subscriber  subscribes to rt/NS/* only, publishes nothing (the autopilot, a ground station)
#   denied      a valid identity whose permissions allow neither reading nor writing rt/NS/*
#   forger      a valid identity from the real CA whose permissions document is signed by the other
#               CA and grants everything (remote peers must refuse it)
#   other-ca/intruder  an identity (and all-granting permissions) from the other CA only
#
# Keys are ECDSA P-256 (Cyclone accepts RSA-2048 or prime256v1; P-256 makes handshakes fast on a Pi).
# This is for tests and bench set-ups: a real deployment keeps its CAs on an offline machine (see
# README.md in this folder). Every run makes new keys.
set -eu

usage() {
  echo "usage: $0 OUTDIR [--namespace NS] [--days N]" >&2
  exit 2
}

[ $# -ge 1 ] || usage
out=$1
shift
ns=insd
days=365
while [ $# -gt 0 ]; do
  case $1 in
    --namespace) [ $# -ge 2 ] || usage; ns=$2; shift 2 ;;
    --days) [ $# -ge 2 ] || usage; days=$2; shift 2 ;;
    *) usage ;;
  esac
done
command -v openssl >/dev/null 2>&1 || { echo "$0: openssl is not installed" >&2; exit 3; }
case $ns in
  *[!A-Za-z0-9_/]* | "") echo "$0: namespace '$ns' is not a ROS 2 name" >&2; exit 2 ;;
esac
ns=$(echo "$ns" | sed -e 's,^/*,,' -e 's,/*$,,')

umask 077
mkdir -p "$out/ca" "$out/other-ca/ca"
out=$(cd "$out" && pwd)

# Permissions validity: from yesterday (clock skew between nodes) for --days days.
not_before=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
org="O=insd-test,C=NL"

new_key() {  # FILE
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$1" 2>/dev/null
}

# A self-signed CA certificate: DIR NAME CN
make_ca() {
  new_key "$1/ca/$2_key.pem"
  openssl req -x509 -new -key "$1/ca/$2_key.pem" -out "$1/$2.pem" -days "$days" \
    -subj "/C=NL/O=insd-test/CN=$3" -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" 2>/dev/null
}

# An identity certificate signed by DIR's identity CA: DIR WHO
make_identity() {
  new_key "$1/$2_key.pem"
  openssl req -new -key "$1/$2_key.pem" -out "$1/ca/$2.csr" -subj "/C=NL/O=insd-test/CN=$2" 2>/dev/null
  openssl x509 -req -in "$1/ca/$2.csr" -CA "$1/identity_ca.pem" -CAkey "$1/ca/identity_ca_key.pem" \
    -CAcreateserial -CAserial "$1/ca/identity_ca.srl" -days "$days" -out "$1/$2_cert.pem" 2>/dev/null
}

# S/MIME signature by the permissions CA of PCA_DIR, as DDS Security requires: XML P7S PCA_DIR
sign() {
  openssl smime -sign -text -in "$1" -out "$2" -signer "$3/permissions_ca.pem" \
    -inkey "$3/ca/permissions_ca_key.pem"
}

# Governance (OMG DDS Security 1.1, 9.4.1.2): no unauthenticated participant may join; discovery,
# liveliness and every topic's data are encrypted; reading and writing need a permission.
write_governance() {  # FILE
  cat >"$1" <<EOF
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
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
}

# One grant (OMG DDS Security 1.1, 9.4.1.3): FILE CN RULES_XML
write_permissions() {
  cat >"$1" <<EOF
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$2">
      <subject_name>CN=$2,$org</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
$3
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

rule() {  # publish|subscribe TOPIC_EXPRESSION
  printf '      <allow_rule>\n        <domains><id_range><min>0</min><max>230</max></id_range></domains>\n'
  printf '        <%s><topics><topic>%s</topic></topics></%s>\n      </allow_rule>\n' "$1" "$2" "$1"
}

# The real PKI.
make_ca "$out" identity_ca "insd test identity CA"
make_ca "$out" permissions_ca "insd test permissions CA"
write_governance "$out/governance.xml"
sign "$out/governance.xml" "$out/governance.p7s" "$out"
for who in insd subscriber denied forger; do make_identity "$out" "$who"; done
write_permissions "$out/insd_permissions.xml" insd "$(rule publish "rt/$ns/*")"
write_permissions "$out/subscriber_permissions.xml" subscriber "$(rule subscribe "rt/$ns/*")"
# denied may only use a topic insd never publishes: a real identity with no business on insd's topics.
write_permissions "$out/denied_permissions.xml" denied "$(rule subscribe "rt/$ns-denied/*")"
for who in insd subscriber denied; do sign "$out/${who}_permissions.xml" "$out/${who}_permissions.p7s" "$out"; done

# The other CA: self-consistent on its own, unknown to the real one.
o=$out/other-ca
make_ca "$o" identity_ca "some other identity CA"
make_ca "$o" permissions_ca "some other permissions CA"
write_governance "$o/governance.xml"
sign "$o/governance.xml" "$o/governance.p7s" "$o"
make_identity "$o" intruder
write_permissions "$o/intruder_permissions.xml" intruder "$(rule publish '*')$(rule subscribe '*')"
sign "$o/intruder_permissions.xml" "$o/intruder_permissions.p7s" "$o"
# forger: real identity, permissions it signed itself (with the other CA's key) granting everything.
write_permissions "$out/forger_permissions.xml" forger "$(rule publish '*')$(rule subscribe '*')"
sign "$out/forger_permissions.xml" "$out/forger_permissions.p7s" "$o"

echo "DDS Security test PKI for namespace '$ns' in $out"
