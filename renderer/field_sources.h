#pragma once

// The world a result is measured in: which error sources of the field model (docs/field-model.md)
// a scene has on, with their settings. `render` writes it into manifest.json ("world"), sweeps
// into their trial rows, and every report prints it beside its figures.

#include <vector>

#include "core/world.h"
#include "renderer/scene.h"

namespace yardstick {

// The sources on, in the error budget's order (calibration, rolling_shutter, compression,
// reference_code, inventory_survey, code_curl, glare, auto_exposure, defocus, vibration,
// hand_flown, sensor_noise). Empty: the paper's world (global shutter, exact calibration,
// lossless frames, flat codes where the survey says). The sensor's sources need the sensor on.
std::vector<FieldSource> FieldSources(const Scene& scene);

// The scene's world as manifest.json records it (core/world.h), for a flight of `frames` frames.
World MakeWorld(const Scene& scene, int frames);

}  // namespace yardstick
