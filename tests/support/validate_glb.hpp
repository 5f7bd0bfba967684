// The Khronos glTF validator (npm package gltf-validator, run by
// validate_glb.js with Node) on a .glb file: its exit status (0: no error)
// and its one-line JSON report, or nullopt when Node or the package is missing (scripts/setup.sh installs
// the package where npm is available; the tests then skip, saying so).
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

struct GltfValidation {
  int status = -1;
  std::string out;
};
inline std::optional<GltfValidation> gltf_validator_report(const std::string& glb, const std::string& node_modules,
                                                        const std::string& source_dir) {
  if (std::system("command -v node >/dev/null 2>&1") != 0 ||
      !std::filesystem::exists(std::filesystem::path(node_modules) / "gltf-validator"))
    return std::nullopt;
  const std::string cmd =
      "NODE_PATH=" + node_modules + " node " + source_dir + "/tests/support/validate_glb.js " + glb + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return GltfValidation{-1, "popen failed"};
  GltfValidation v;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) v.out += buf;
  const int status = pclose(p);
  v.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return v;
}
