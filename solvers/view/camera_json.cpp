#include "view/camera_json.h"

#include <cmath>

namespace lumiflow::view {

namespace {

// Finite and within the coordinate bound, which also bounds the camera rays' origins.
void check_point(const ParamReader& r, const std::string& key, const Vec3& p, const std::string& what) {
  bool inside = true;
  for (int a = 0; a < 3; ++a) inside &= std::fabs(p[a]) <= kMaxSceneCoordinate;
  r.check(key, inside, what + " within ±1e15 scene units");
}

}  // namespace

void read_camera(ParamReader r, CameraDesc& c) {
  r.document(kCameraDocs);
  r.get("position", c.position).get("look_at", c.look_at).get("up", c.up).get("fov_deg", c.fov_deg);
  r.get_in("width", c.width, 1, kMaxImageSide).get_in("height", c.height, 1, kMaxImageSide);
  r.check("fov_deg", c.fov_deg > 0 && c.fov_deg < 180, "a vertical field of view in (0, 180) degrees");
  check_point(r, "position", c.position, "a position");
  check_point(r, "look_at", c.look_at, "a point");
  r.check("look_at", length_squared(c.look_at - c.position) > 0, "a point other than the camera position");
  r.check("up", length_squared(cross(c.up, c.position - c.look_at)) > 0, "an up vector not parallel to the view direction");
  r.finish();
}

}  // namespace lumiflow::view
