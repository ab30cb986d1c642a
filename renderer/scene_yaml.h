#pragma once

// Scene files (scenes/*.yaml, schema in docs/reference/scene-format.md) to the plain-data Scene, and the
// resolved scene back to YAML (every generated object, code and keyframe explicit, seeds
// included), which loads again into the same Scene.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "renderer/scene.h"

namespace yardstick {

// The most frames a scene may produce (given as `frames` or from the flight's duration and fps).
inline constexpr int kMaxSceneFrames = 1'000'000;

// Parses and resolves a scene: generates the inventory layout and the flight. `seed` is
// `render --seed` (the file's `seed` or 0 when unset); it seeds the layout unless the file
// fixes `layout_seed`. Throws InputError naming the file, line, field and value of what is
// wrong: YAML syntax, a missing field, an unknown key, a wrong type, an impossible value, an
// asset that does not exist, a payload outside the schema.
Scene LoadSceneFile(const std::filesystem::path& path, std::optional<uint64_t> seed = std::nullopt);
// The same from text; `source` names the file in messages and anchors relative asset paths.
Scene ParseSceneYaml(const std::string& text, const std::filesystem::path& source,
                     std::optional<uint64_t> seed = std::nullopt);

// The resolved scene as YAML in the same schema (trajectory as keyframes, objects and markers
// explicit, layout_seed fixed). Doubles are written with 17 significant digits.
std::string ResolvedSceneYaml(const Scene& scene);

// Where a bare asset name ("carton") is looked for: <scene dir>/assets/<name>.obj, then the
// project's scenes/assets/<name>.obj.
std::filesystem::path BuiltInScenesDir();

}  // namespace yardstick
