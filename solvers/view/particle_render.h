// Shaded renders of 3D particles (the seed's "rendered particles", Figs. 8–11) through the
// renderer's pinhole camera (Camera, NRenderer semantics): every particle a sphere,
// Lambert-shaded by one directional light plus ambient, coloured by the framework's density
// ramp (sph/drivers/frames.h), drawn with a z-buffer; the container's floor and far walls drawn faintly
// behind the fluid.
//
// The splat: each sphere's screen rectangle is the bounding rectangle of its bounding cube's
// eight projected corners (Camera::project; a sphere with a corner at or behind the
// camera plane is skipped). Every pixel in it whose centre ray (camera.shoot((x + ½)/W,
// (H − 1 − y + ½)/H)) hits the sphere gets the exact ray–sphere depth t and normal n and is
// kept if t is smaller than the z-buffer's (strictly: of equal depths the lower particle index
// wins). Colour = ramp · (ambient + (1 − ambient) max(0, n·l)). Rows are split into bands of
// kSplatBand rows, processed in parallel; each band visits its spheres in index order, so the
// image is the same bits for any thread count.
//
// The container (when `container`): a pixel whose ray passes through the box shows the face
// through which it leaves it (the inside of the floor or of a far wall, never a near wall):
// the floor a checkerboard of `floor_tile` squares in two light greys, the walls lighter, at
// the exit distance, so every particle inside is in front; the far and silhouette edges as
// grey lines one pixel wide (BoxOutline).
//
// Parameters (ParticleRenderParams, defaults):
//   camera           default_particle_camera(...): a 3/4 view, see there
//   sphere_radius    0.5     sphere radius in particle spacings (spheres of touching neighbours)
//   light_direction  (−0.3, −0.6, 1)  towards the light (normalised), world coordinates
//   ambient          0.3
//   background       (1, 1, 1)  white, as the side-view frames
//   container        true
//   floor_tile       0.1 m
#pragma once
#include <array>
#include <vector>

#include "core/image.h"
#include "core/vec.h"
#include "view/camera.h"

namespace lumiflow::view {

inline constexpr int kSplatBand = 4;

struct SplatSphere {
  Vec3 centre;
  double radius = 0.0;
  Vec3 colour;
};

struct SplatShading {
  Vec3 light_direction{-0.3, -0.6, 1.0};
  double ambient = 0.3;
  Vec3 background{1.0, 1.0, 1.0};
  bool container = true;
  Vec3 box_lo, box_hi;  // the container
  int up_axis = 2;      // its floor is the box_lo face of this axis
  double floor_tile = 0.1;
};

struct SplatImage {
  Image image;                 // RGB, row 0 at the top
  std::vector<double> depth;   // per pixel (row-major): ray distance of the visible sphere, +inf where none
  std::vector<int> particle;   // per pixel: index of the visible sphere, −1 where none
};

SplatImage splat_spheres(const std::vector<SplatSphere>& spheres, const CameraDesc& camera,
                         const SplatShading& shading);

struct ParticleRenderParams {
  CameraDesc camera;
  double sphere_radius = 0.5;  // × spacing
  SplatShading shading;
};

// The default camera: frame_box of the container seen from azimuth 45° between the
// first horizontal axis and minus the second (for z up: from +x, −y, across the diagonal of
// the two-blocks scene), 30° above the horizontal, 40° field of view, size × size pixels.
CameraDesc default_particle_camera(const Vec3& box_lo, const Vec3& box_hi, int up_axis, int size);

}  // namespace lumiflow::view
