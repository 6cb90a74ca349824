// The viewing pieces the renderer shares with the other families (solvers/view/): rays and
// boxes, the pinhole camera, the box outline. Named here so render code says Ray, not view::Ray.
#pragma once
#include "view/box_outline.h"
#include "view/camera.h"
#include "view/ray.h"

namespace lumiflow::render {

using view::Aabb;
using view::BoxOutline;
using view::Camera;
using view::CameraDesc;
using view::frame_box;
using view::kInfinity;
using view::Ray;

}  // namespace lumiflow::render
