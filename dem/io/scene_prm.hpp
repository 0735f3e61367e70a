#pragma once
// Scene files: deal.II ParameterHandler .prm files with documented defaults and
// ranges. Errors name the parameter, its value, the allowed range and the line.
#include <filesystem>
#include <string>
#include <vector>

#include "dem/scene.hpp"
#include "io/parameter_override.hpp"  // Override, parse_override

namespace gouge::io {

// The complete commented parameter file with every default.
std::string default_scene_text();

struct ParsedScene {
  dem::SceneParameters scene;
  std::string used_text;  // every parameter with the value used, as a .prm file
};

// Reads a scene, applies the overrides and validates it; throws dem::ParameterError
// with a message for the user.
ParsedScene read_scene(const std::filesystem::path& path, const std::vector<Override>& overrides = {});
ParsedScene read_scene_text(const std::string& text, const std::string& source_name,
                            const std::vector<Override>& overrides = {});

}  // namespace gouge::io
