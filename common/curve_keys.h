// CurveZMQ key files: a key pair per learner and per worker, and the learner's list of allowed workers.
//   NAME.key  (mode 0600)  "public-key = Z85" and "secret-key = Z85" lines: the owner's pair
//   NAME.pub               "NAME Z85": one line of an allowed-keys file (`cat *.pub > allowed_keys`)
//   allowed-keys file      one "NAME Z85" a line; a line starting with '#' is a comment
// Z85 is ZeroMQ's text form of a 32-byte key (40 characters).
#pragma once
#include <map>
#include <string>

namespace fishrl {

struct CurveKeyPair {
  std::string public_z85, secret_z85;
};

// A new random pair (zmq_curve_keypair); throws if libzmq was built without CURVE.
CurveKeyPair generate_curve_key_pair();
// Writes DIR/NAME.key (0600) and DIR/NAME.pub; refuses to overwrite an existing file.
void write_curve_key_files(const std::string& dir, const std::string& name, const CurveKeyPair& pair);

// Reads a .key file; throws naming the file and what is wrong (missing, unreadable, too open, malformed).
CurveKeyPair load_curve_key_pair(const std::string& path);
// The public key of a .pub file, a .key file or an allowed-keys line file with one entry.
std::string load_curve_public_key(const std::string& path);
// Allowed workers: public key (Z85) -> name. Throws on a malformed line (file:line named) or a repeat.
std::map<std::string, std::string> load_allowed_curve_keys(const std::string& path);

// True for 40 characters of ZeroMQ's Z85 alphabet that decode to 32 bytes.
bool is_z85_key(const std::string& s);

}  // namespace fishrl
