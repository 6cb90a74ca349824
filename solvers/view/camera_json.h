// The JSON camera object {position, look_at, up, fov_deg, width, height} of render scenes and
// of the euler and sph experiments' renders, with NRenderer's semantics (view/camera.h).
#pragma once
#include "core/param_reader.h"
#include "view/camera.h"

namespace lumiflow::view {

inline constexpr ParamDoc kCameraDocs[] = {
    {"position", "scene units", "the pinhole"},
    {"look_at", "scene units", "the point at the image centre"},
    {"up", "", "the direction that is up in the image (need not be unit or orthogonal)"},
    {"fov_deg", "deg", "vertical field of view"},
    {"width", "px", "image width"},
    {"height", "px", "image height"},
};

// Absent keys keep the values `c` holds; the reader's unknown keys are errors.
void read_camera(ParamReader r, CameraDesc& c);

}  // namespace lumiflow::view
