#!/usr/bin/env bash
# Makes a TEST public-key infrastructure for DDS Security with openssl: an identity CA, a
# permissions CA, one identity (ECDSA P-256 key + certificate) per file in permissions/, the
# governance document and each identity's permissions document, both signed (S/MIME) by the
# permissions CA. Keys are written unencrypted: this is for tests and lab set-ups, never for a
# vehicle (docs/security.md says what a deployment does instead).
#
# Usage: config/security/make_test_pki.sh OUT_DIR [--days N]
#
# OUT_DIR/ca/                    CA keys and certificates (keep the keys off the vehicle)
# OUT_DIR/<identity>/            one folder per identity, what `--secure OUT_DIR/<identity>` reads:
#   identity_ca.cert.pem         the CA that authenticates peers
#   cert.pem, key.pem            this identity's certificate and private key
#   permissions_ca.cert.pem      the CA that signed the governance and permissions documents
#   governance.p7s               governance.xml, signed
#   permissions.p7s              permissions/<identity>.xml filled in and signed (+ .xml in clear)
# Identities: the basenames of config/security/permissions/*.xml (bridge, dogm_node, ...).
# OUT_DIR must not exist or be empty (nothing is overwritten). Exit 2 on bad arguments.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
die() { echo "make_test_pki: $*" >&2; exit 2; }

out="" days=365
while [ $# -gt 0 ]; do
  case "$1" in
    --days) days="${2:-}"; shift 2 ;;
    -h|--help) sed -n '2,19p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1'" ;;
    *) [ -z "$out" ] || die "one OUT_DIR only"; out="$1"; shift ;;
  esac
done
[ -n "$out" ] || die "usage: make_test_pki.sh OUT_DIR [--days N]"
[[ "$days" =~ ^[1-9][0-9]*$ ]] || die "--days must be a positive integer"
command -v openssl >/dev/null || die "openssl not found (scripts/bootstrap.sh installs it)"
if [ -e "$out" ] && [ -n "$(ls -A "$out" 2>/dev/null)" ]; then
  die "'$out' exists and is not empty"
fi
mkdir -p "$out"
umask 077
out="$(cd "$out" && pwd)"
ca="$out/ca"
mkdir -p "$ca"
log="$ca/openssl.log"
: >"$log"
ossl() { openssl "$@" >>"$log" 2>&1 || { tail -n 5 "$log" >&2; die "openssl $1 failed"; }; }

# Validity of the permissions grants: from a day ago (clock skew between ECUs) for --days days.
not_before="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"

leaf_ext="$ca/leaf.ext"
cat >"$leaf_ext" <<'EOF'
[leaf]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
EOF

make_ca() {  # file prefix, common name, key usage
  ossl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$ca/$1.key.pem"
  ossl req -new -x509 -sha256 -days "$days" -key "$ca/$1.key.pem" -out "$ca/$1.cert.pem" \
    -subj "/C=DE/O=rdogm test/CN=$2" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,$3"
}
make_ca identity_ca "rdogm test identity CA" keyCertSign,cRLSign
# The permissions CA signs the documents itself: without digitalSignature OpenSSL (and so Fast
# DDS) rejects the signature ("unsuitable certificate purpose").
make_ca permissions_ca "rdogm test permissions CA" keyCertSign,cRLSign,digitalSignature

sign() {  # in, out: S/MIME (clear text) signed by the permissions CA, verified as Fast DDS does
  ossl smime -sign -text -in "$1" -out "$2" -signer "$ca/permissions_ca.cert.pem" \
    -inkey "$ca/permissions_ca.key.pem"
  ossl smime -verify -text -in "$2" -CAfile "$ca/permissions_ca.cert.pem" -out /dev/null
}
sign "$here/governance.xml" "$out/governance.p7s"

shopt -s nullglob
templates=("$here"/permissions/*.xml)
[ ${#templates[@]} -gt 0 ] || die "no permissions templates in $here/permissions"
serial=1
for template in "${templates[@]}"; do
  id="$(basename "$template" .xml)"
  [ "$id" != ca ] || die "an identity cannot be named 'ca'"
  dir="$out/$id"
  mkdir -p "$dir"
  ossl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/key.pem"
  ossl req -new -sha256 -key "$dir/key.pem" -out "$ca/$id.csr.pem" \
    -subj "/C=DE/O=rdogm test/CN=$id" -config /dev/null
  serial=$((serial + 1))
  ossl x509 -req -sha256 -days "$days" -in "$ca/$id.csr.pem" -CA "$ca/identity_ca.cert.pem" \
    -CAkey "$ca/identity_ca.key.pem" -set_serial "$serial" -extfile "$leaf_ext" -extensions leaf \
    -out "$dir/cert.pem"
  # The grant's subject is the certificate's subject as Fast DDS prints it (RFC 2253 order).
  subject="$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
  sed -e "s|@SUBJECT_NAME@|$subject|" -e "s|@NOT_BEFORE@|$not_before|" \
    -e "s|@NOT_AFTER@|$not_after|" "$template" >"$dir/permissions.xml"
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  cp "$ca/identity_ca.cert.pem" "$ca/permissions_ca.cert.pem" "$out/governance.p7s" "$dir/"
  ossl verify -CAfile "$ca/identity_ca.cert.pem" "$dir/cert.pem"
done
# Certificates and signed documents are public; only the keys stay owner-only.
chmod 0644 "$out"/*/*.pem "$out"/*/*.p7s "$out"/*/*.xml "$out/governance.p7s"
chmod 0600 "$out"/*/key.pem "$ca"/*.key.pem
chmod 0755 "$out" "$out"/*/
chmod 0700 "$ca"
echo "make_test_pki: ${#templates[@]} identities in $out (valid $days days)"
