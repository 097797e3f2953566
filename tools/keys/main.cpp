// fishrl-keys: CurveZMQ key pairs for authenticated workers (docs/service.md, Authenticated workers).
//   fishrl-keys gen NAME [--dir DIR]   DIR/NAME.key (secret, 0600) and DIR/NAME.pub
//   fishrl-keys show FILE              the public key line of a .key or .pub file ("NAME KEY")
//   fishrl-keys check FILE             an allowed-keys file: every line parses, no key twice
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "curve_keys.h"

int main(int argc, char** argv) {
  CLI::App app{"fishrl-keys: CurveZMQ key pairs for the learner and its workers"};
  app.require_subcommand(1);
  std::string name, dir = ".", file;
  auto* gen = app.add_subcommand("gen", "make NAME.key (secret, mode 0600) and NAME.pub in --dir");
  gen->add_option("name", name, "key name: the learner's, or a worker host's")->required();
  gen->add_option("--dir", dir, "where to write the two files");
  auto* show =
      app.add_subcommand("show", "print the public key of a .key or .pub file as an allowed-keys line");
  show->add_option("file", file)->required();
  auto* check = app.add_subcommand("check", "check an allowed-keys file");
  check->add_option("file", file)->required();
  CLI11_PARSE(app, argc, argv);
  try {
    if (*gen) {
      const auto pair = fishrl::generate_curve_key_pair();
      fishrl::write_curve_key_files(dir, name, pair);
      const auto base = std::filesystem::path(dir) / name;
      std::printf("%s.key (secret: stays on this host) and %s.pub (public: %s)\n", base.c_str(), base.c_str(),
                  pair.public_z85.c_str());
    } else if (*show) {
      const std::string key = fishrl::load_curve_public_key(file);
      std::printf("%s %s\n", std::filesystem::path(file).stem().c_str(), key.c_str());
    } else {
      const auto allowed = fishrl::load_allowed_curve_keys(file);
      std::printf("%s: %zu allowed keys\n", file.c_str(), allowed.size());
      for (const auto& [key, who] : allowed) std::printf("  %s %s\n", who.c_str(), key.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fishrl-keys: %s\n", e.what());
    return 2;
  }
  return 0;
}
