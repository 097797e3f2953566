#include "curve_keys.h"

#include <sys/stat.h>
#include <zmq.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fishrl {

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::ifstream open_or_throw(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(std::string(what) + " " + path + ": cannot be read (fishrl-keys gen makes one)");
  return in;
}

}  // namespace

bool is_z85_key(const std::string& s) {
  if (s.size() != 40) return false;
  uint8_t raw[32];
  return zmq_z85_decode(raw, s.c_str()) != nullptr;
}

CurveKeyPair generate_curve_key_pair() {
  if (!zmq_has("curve")) throw std::runtime_error("this libzmq has no CURVE support");
  char pub[41], sec[41];
  if (zmq_curve_keypair(pub, sec) != 0) throw std::runtime_error("zmq_curve_keypair failed");
  return {pub, sec};
}

void write_curve_key_files(const std::string& dir, const std::string& name, const CurveKeyPair& pair) {
  namespace fs = std::filesystem;
  if (name.empty() || name.find_first_of(" \t/\n#") != std::string::npos)
    throw std::runtime_error("key name '" + name + "': use letters, digits, '-', '_' or '.'");
  fs::create_directories(dir);
  const fs::path key = fs::path(dir) / (name + ".key"), pub = fs::path(dir) / (name + ".pub");
  for (const auto& p : {key, pub})
    if (fs::exists(p)) throw std::runtime_error(p.string() + " exists: not overwritten (remove it first)");
  {
    // Created 0600 before the secret is written, so it is never readable by others.
    std::ofstream out(key);
    if (!out) throw std::runtime_error(key.string() + ": cannot be written");
    fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
    out << "# fishrl CURVE key pair '" << name << "': keep secret (give others " << name << ".pub)\n"
        << "public-key = " << pair.public_z85 << "\n"
        << "secret-key = " << pair.secret_z85 << "\n";
  }
  std::ofstream out(pub);
  if (!out) throw std::runtime_error(pub.string() + ": cannot be written");
  out << name << " " << pair.public_z85 << "\n";
}

CurveKeyPair load_curve_key_pair(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && (st.st_mode & 077))
    throw std::runtime_error("key file " + path + " is readable by others (chmod 600 " + path + ")");
  auto in = open_or_throw(path, "key file");
  CurveKeyPair pair;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    // "public-key = KEY" / "secret-key = KEY"; '=' is also a Z85 character, so the name is matched first.
    const std::string where = path + ":" + std::to_string(n);
    std::string* slot = line.rfind("public-key", 0) == 0   ? &pair.public_z85
                        : line.rfind("secret-key", 0) == 0 ? &pair.secret_z85
                                                           : nullptr;
    const auto eq = line.find('=');
    if (!slot || eq == std::string::npos || !trim(line.substr(10, eq - 10)).empty())
      throw std::runtime_error(where +
                               ": expected 'public-key = KEY' or 'secret-key = KEY' (a .pub file is not a "
                               "key pair)");
    const std::string v = trim(line.substr(eq + 1));
    if (!is_z85_key(v)) throw std::runtime_error(where + ": not a 40-character Z85 key");
    *slot = v;
  }
  if (pair.secret_z85.empty() || pair.public_z85.empty())
    throw std::runtime_error("key file " + path +
                             " lacks its public-key or secret-key line (a .pub file is not a key pair)");
  char derived[41];
  if (zmq_curve_public(derived, pair.secret_z85.c_str()) != 0 || pair.public_z85 != derived)
    throw std::runtime_error("key file " + path + ": the public key does not belong to the secret key");
  return pair;
}

std::string load_curve_public_key(const std::string& path) {
  auto in = open_or_throw(path, "public key file");
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("public-key", 0) == 0) {  // a .key file
      const std::string v = trim(line.substr(line.find('=') + 1));
      if (is_z85_key(v)) return v;
    }
    std::istringstream words(line);
    std::string a, b;
    words >> a >> b;
    const std::string key = b.empty() ? a : b;  // "NAME KEY" or a bare key
    if (is_z85_key(key)) return key;
    throw std::runtime_error(path + ":" + std::to_string(n) + ": not a public key (expected 'NAME Z85KEY')");
  }
  throw std::runtime_error("public key file " + path + " is empty");
}

std::map<std::string, std::string> load_allowed_curve_keys(const std::string& path) {
  auto in = open_or_throw(path, "allowed-keys file");
  std::map<std::string, std::string> allowed;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;  // whole-line comments only: '#' is a Z85 character
    std::istringstream words(line);
    std::string name, key, extra;
    words >> name >> key >> extra;
    const std::string where = path + ":" + std::to_string(n);
    if (!extra.empty() || !is_z85_key(key))
      throw std::runtime_error(where + ": expected 'NAME Z85KEY' (a line of a .pub file)");
    if (!allowed.emplace(key, name).second)
      throw std::runtime_error(where + ": key of '" + name + "' listed before as '" + allowed[key] + "'");
  }
  return allowed;
}

}  // namespace fishrl
