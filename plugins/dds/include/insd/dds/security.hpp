// DDS Security for a participant: the files an identity needs, their checks, and the participant
// QoS properties (OMG DDS Security 1.1, 9.3.1 / 9.4.1: dds.sec.*) that turn Cyclone's builtin
// authentication, access control and cryptography plugins on. Shared by the dds sink and
// insd-echo, so a subscriber is configured exactly the way insd is.
//
// The properties are set on the participant's QoS rather than in the Cyclone XML, so one XML (the
// network: interfaces, peers) serves both secure and plain participants, and the files are checked
// here with a clear error naming the one that is wrong instead of a bare "cannot create
// participant" from deep inside Cyclone.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <dds/dds.h>

#include "insd/plugin.hpp"

namespace insd::dds {

// Absolute paths once resolved. The default names are those deploy/dds-security/make-test-pki.sh
// writes, so a folder from it (or laid out the same way) needs only its path and an identity name.
struct SecurityFiles {
  std::string identity_ca;           // PEM: the CA that signs every node's identity
  std::string identity_certificate;  // PEM: this node's certificate (its subject is its name)
  std::string private_key;           // PEM: this node's key; must not be readable by others
  std::string permissions_ca;        // PEM: the CA that signs governance and permissions
  std::string governance;            // S/MIME-signed governance XML (domain-wide rules)
  std::string permissions;           // S/MIME-signed permissions XML (this node's grants)
  std::string plugin_dir;            // folder of libdds_security_{auth,ac,crypto}.so; "" = find it
};

// The files of identity `who` in `dir`: identity_ca.pem, permissions_ca.pem, governance.p7s,
// <who>_cert.pem, <who>_key.pem, <who>_permissions.p7s.
SecurityFiles security_files_in(const std::string& dir, std::string_view who);

// The folder holding Cyclone's security plugins: beside the libddsc this process loaded (Debian
// puts them in <libdir>/libddsc0debian/), or nullopt when they are not installed.
std::optional<std::string> find_security_plugin_dir();

// Makes every path absolute (relative ones against `base_dir`), fills plugin_dir when empty, and
// checks that each file is a readable regular file and that the private key is not readable by
// others. The error names the option and the file.
Status resolve_security_files(SecurityFiles& files, const std::string& base_dir);

// Adds the dds.sec.* properties for `files` (resolved) to a participant QoS.
void add_security_properties(dds_qos_t* qos, const SecurityFiles& files);

}  // namespace insd::dds
