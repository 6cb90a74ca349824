// The JSON camera object {position, look_at, up, fov_deg, width, height} of render scenes and
// of the euler and sph experiments' renders, with NRenderer's semantics (view/camera.h).
#pragma once
#include "core/param_reader.h"
#include "view/camera.h"

namespace lumiflow::view {

// Absent keys keep the values `c` holds; the reader's unknown keys are errors.
void read_camera(ParamReader r, CameraDesc& c);

}  // namespace lumiflow::view
