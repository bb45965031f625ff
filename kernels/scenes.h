#pragma once
// Built-in synthetic scenes and the YAML scene format (docs/synthetic-camera.md).
#include <string>
#include <vector>

#include "kernels/synth_camera.h"

namespace plensim {

// The product's embedded default scene.
inline constexpr const char* kDefaultSceneName = "r5_default";

std::vector<std::string> builtin_scene_names();
// Throws InputError listing the valid names for an unknown one.
SceneDescription builtin_scene(const std::string& name);

// Throws InputError("file:line: key 'path.to.key': what is wrong"); unknown keys are errors.
// Also reads scene.json files written by write_rendered_scene (JSON is YAML).
SceneDescription read_scene_yaml(const std::string& path);

}  // namespace plensim
