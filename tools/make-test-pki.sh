#!/usr/bin/env bash
# Make a throw-away DDS Security PKI for pdrnav's live mode (Fast DDS builtin plugins
# PKI-DH / Access-Permissions / AES-GCM-GMAC), with openssl only:
#   bash tools/make-test-pki.sh DIR [--days N]
# Writes into DIR (created if missing; existing files are overwritten, so re-running is safe):
#   ca.key ca.pem                      test CA: identity CA *and* permissions CA
#   R.key R.pem                        identity of role R, signed by the CA   (R = node console replay)
#   permissions-R.xml permissions-R.p7s  what R may publish/subscribe, S/MIME-signed by the CA
#   governance.xml governance.p7s      domain rules: everything authenticated, access-controlled, encrypted
# --days N: validity of the certificates and of the permission grants, from now (default 3650;
#           grants start one day back, see not_before below).
# TEST ONLY: the CA key lies unprotected next to everything else.
set -euo pipefail

prog=make-test-pki
usage="usage: bash tools/make-test-pki.sh DIR [--days N]   (see the comment at the top of tools/make-test-pki.sh)"
die() { echo "$prog: $*" >&2; exit 1; }

dir="" days=3650
while (($#)); do
  case "$1" in
    -h|--help) echo "$usage"; sed -n '2,12p' "$0"; exit 0 ;;
    --days) (($# >= 2)) || die "--days needs a value"; days=$2; shift 2 ;;
    --days=*) days=${1#--days=}; shift ;;
    -*) die "unknown option $1 ($usage)" ;;
    *) [[ -z $dir ]] || die "only one DIR may be given ($usage)"; dir=$1; shift ;;
  esac
done
[[ -n $dir ]] || die "missing DIR ($usage)"
[[ $days =~ ^[1-9][0-9]*$ ]] || die "--days must be a positive integer, got '$days'"
command -v openssl >/dev/null || die "openssl not found (apt-get install openssl)"
mkdir -p "$dir" 2>/dev/null || die "cannot create directory $dir"
[[ -w $dir ]] || die "$dir is not writable"

# Temporary files (openssl extension files, CSRs) live outside DIR and are always removed.
tmp=$(mktemp -d) || die "cannot create a temporary directory"
trap 'rm -rf "$tmp"' EXIT

# Run openssl quietly; on failure turn its (multi-line) complaint into our one-line message.
ossl() {
  if ! openssl "$@" >"$tmp/out" 2>"$tmp/err"; then
    die "openssl $1 failed: $(grep -v '^\s*$' "$tmp/err" | head -n 1)"
  fi
}
wrote() { echo "wrote $dir/$1"; }

# ECDSA P-256 (prime256v1) keys with SHA-256 signatures: what Fast DDS' PKI-DH handles best
# (its ECDSA-SHA256 + ECDH path); the CA and all identities use it.
subject() { echo "/C=XX/O=pdrnav test/CN=$1"; }

# The CA. OpenSSL 3 only accepts an issuer that is marked CA:TRUE with keyCertSign, so the
# extensions are spelled out (-config /dev/null: nothing from the machine's openssl.cnf).
ossl ecparam -name prime256v1 -genkey -noout -out "$dir/ca.key"
chmod 600 "$dir/ca.key"; wrote ca.key
ossl req -new -x509 -sha256 -key "$dir/ca.key" -subj "$(subject "pdrnav test CA")" -days "$days" \
  -config /dev/null -addext "basicConstraints=critical,CA:TRUE" \
  -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
  -addext "subjectKeyIdentifier=hash" -out "$dir/ca.pem"
wrote ca.pem

# Leaf certificates: an end entity that signs the handshake (digitalSignature) and does ECDH
# (keyAgreement); not a CA.
cat >"$tmp/leaf.ext" <<'EOF'
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid, issuer
EOF

# Permission grants are only valid between not_before and not_after; Fast DDS checks them when
# a participant is created and when a remote one is validated. Fast DDS 2.9 takes them as the
# *local* time of the checking process (a "Z" or "+00:00" suffix is not accepted), so a grant
# starting "now" in UTC is still in the future for a process with TZ west of UTC (checked:
# TZ=America/New_York refuses it). not_before is therefore set one day back, which covers every
# time zone; not_after is now + --days (in UTC, so at worst 14 h short of that in local time).
not_before=$(date -u -d "-1 day" +%Y-%m-%dT%H:%M:%S) || die "date cannot compute yesterday"
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S) || die "date cannot compute now + $days days"

# Domain ids 0..232 (all valid DDS domain ids), so tests can use any fresh domain.
domains='<domains><id_range><min>0</min><max>232</max></id_range></domains>'

# Sign an XML document with the CA as S/MIME (clear text + detached signature in one file,
# -text adds the "Content-Type: text/plain" header Fast DDS' PKCS7_verify(..., PKCS7_TEXT) expects).
sign() {
  ossl smime -sign -text -in "$dir/$1.xml" -signer "$dir/ca.pem" -inkey "$dir/ca.key" -md sha256 \
    -out "$dir/$1.p7s"
  ossl smime -verify -text -in "$dir/$1.p7s" -CAfile "$dir/ca.pem" -out /dev/null
  wrote "$1.p7s"
}

# topics TAG T...: <topics> block for the given topic names.
topics() {
  local t
  printf '          <topics>\n'
  for t in "$@"; do printf '            <topic>%s</topic>\n' "$t"; done
  printf '          </topics>\n'
}

# Who may publish / subscribe what (default DENY: anything not listed is refused).
declare -A pubs subs
pubs[node]="pdrnav/footfalls pdrnav/status";      subs[node]="pdrnav/imu pdrnav/commands"
pubs[console]="pdrnav/commands";                   subs[console]="pdrnav/footfalls pdrnav/status"
pubs[replay]="pdrnav/imu";                         subs[replay]="pdrnav/footfalls pdrnav/status"

for role in node console replay; do
  ossl ecparam -name prime256v1 -genkey -noout -out "$dir/$role.key"
  chmod 600 "$dir/$role.key"; wrote "$role.key"
  ossl req -new -sha256 -key "$dir/$role.key" -subj "$(subject "$role")" -config /dev/null \
    -out "$tmp/$role.csr"
  ossl x509 -req -sha256 -in "$tmp/$role.csr" -CA "$dir/ca.pem" -CAkey "$dir/ca.key" \
    -set_serial "0x$(openssl rand -hex 8)" -days "$days" -extfile "$tmp/leaf.ext" -out "$dir/$role.pem"
  ossl verify -CAfile "$dir/ca.pem" "$dir/$role.pem"
  wrote "$role.pem"

  # subject_name must be the certificate subject in RFC 2253 form, i.e. as
  # `openssl x509 -subject -nameopt RFC2253` prints it: most specific first, "CN=node,O=pdrnav
  # test,C=XX". Fast DDS 2.9 compares in order (checked: "C=XX, O=pdrnav test, CN=node" and the
  # "/C=XX/O=pdrnav test/CN=node" form are refused, without a message naming the cause), so it is
  # taken from the certificate rather than written by hand.
  sn=$(openssl x509 -in "$dir/$role.pem" -noout -subject -nameopt RFC2253) || die "cannot read subject of $role.pem"
  sn=${sn#subject=}
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated by tools/make-test-pki.sh: permissions of the pdrnav "$role" role. TEST ONLY. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="pdrnav_${role}">
      <subject_name>$sn</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        $domains
        <publish>
EOF
    # shellcheck disable=SC2086  # word splitting of the topic lists is intended
    topics ${pubs[$role]}
    cat <<EOF
        </publish>
        <subscribe>
EOF
    # shellcheck disable=SC2086
    topics ${subs[$role]}
    cat <<EOF
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$dir/permissions-$role.xml"
  wrote "permissions-$role.xml"
  sign "permissions-$role"
done

# Governance: nobody without a valid identity joins (allow_unauthenticated_participants false,
# enable_join_access_control true), and discovery, liveliness, every RTPS message and every
# pdrnav topic's metadata and data are encrypted. The "*" rule makes any other topic just as
# strict instead of falling back to the plugin's permissive default. Fast DDS' parser wants the
# elements in exactly this (OMG schema) order.
topic_rule() {
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
EOF
}
{
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated by tools/make-test-pki.sh: pdrnav domain governance. TEST ONLY. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domains
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
EOF
  topic_rule 'pdrnav/*'
  topic_rule '*'
  cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
} >"$dir/governance.xml"
wrote governance.xml
sign governance
