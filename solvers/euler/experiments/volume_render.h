// Volume rendering of a 3D smoke grid through the renderer's pinhole camera
// (render::Camera, NRenderer semantics): emission–absorption of the density, solid cells
// opaque and Lambert-shaded, the grid box's edges drawn as thin lines.
//
// World coordinates are the grid's: cell c spans [c·h, (c+1)·h] on every axis, z up.
// For each pixel (x, y) (row 0 at the top) one ray through the pixel centre,
// camera.shoot((x + ½)/W, (H − 1 − y + ½)/H), enters and leaves the grid's bounding box by the
// slab test and is then walked cell by cell with a 3D DDA (Amanatides & Woo 1987), which
// visits every cell the ray crosses with the exact length of the chord in it. The density is
// piecewise constant per cell, so the march is exact (no step size): with extinction σ per
// unit density and length, emission equal to absorption (white smoke), a chord of length s in
// a cell of density ρ has optical depth τ = σ ρ s and
//   L += T (1 − e^{−τ}) · smoke,   T ← T e^{−τ},
// i.e. L = ∫ σρ(s) e^{−∫₀ˢ σρ} ds, and the pixel is L + T · (what the ray ends on): the first
// solid cell it enters (the cube, colour `solid` × (ambient + (1 − ambient) max(0, n·l)) with
// n the normal of the cell face the ray came through), the far box edge (outline) or the
// background. Negative densities (interpolation undershoot) count as 0.
//
// Parameters (VolumeRenderParams, defaults):
//   camera           default_volume_camera(n, h): a 3/4 view, see there
//   extinction       1.0           σ per unit density and length (the previous image's)
//   smoke            (1, 1, 1)     emitted colour per unit absorbed
//   background       (0, 0, 0)     black
//   solid            (0, 1, 0)     green, the framework's solid colour
//   light_direction  (−0.5, −0.8, 1) towards the directional light (normalised)
//   ambient          0.3
//   outline_pixels   1.5           width of the box edges in pixels (0: none); the near edges
//                                  are drawn over the smoke, the far ones behind it
//   outline          (0.4, 0.4, 0.4)
#pragma once
#include "core/image.h"
#include "core/vec.h"
#include "euler/grid/mac_grid.h"
#include "render/scene/camera.h"

namespace lumiflow::euler {

struct VolumeRenderParams {
  render::CameraDesc camera;
  double extinction = 1.0;
  Vec3 smoke{1.0, 1.0, 1.0};
  Vec3 background{0.0, 0.0, 0.0};
  Vec3 solid{0.0, 1.0, 0.0};
  Vec3 light_direction{-0.5, -0.8, 1.0};
  double ambient = 0.3;
  double outline_pixels = 1.5;
  Vec3 outline{0.4, 0.4, 0.4};
};

// What one ray sees.
struct VolumeSample {
  Vec3 radiance;              // the pixel colour
  double transmittance = 1;   // T from the box entry to where the ray ends (solid or exit)
  double optical_depth = 0;   // ∫ σρ ds over that part
  bool hit_solid = false;
  Vec3 normal;                // hit_solid: the face normal, pointing against the ray
  double t_hit = 0;           // hit_solid: distance to the solid face
  int cells = 0;              // fluid cells visited
};

// The default camera for a grid of `cells` cells of size h: render::frame_box of the grid box
// seen from azimuth 35° (from −x towards −y) and 20° above the horizontal, z up, 40° vertical
// field of view, 256×256 pixels.
render::CameraDesc default_volume_camera(const IVec<3>& cells, double h);

// One ray (unit direction). `outline_half_width_per_distance`: half the outline width in world
// units per unit distance from the ray origin (0: no outline).
VolumeSample march_ray(const MacGrid<3>& g, const render::Ray& ray, const VolumeRenderParams& p,
                       double outline_half_width_per_distance = 0.0);

// The RGB image, rows in parallel (each pixel is a function of its index alone: the same bits
// for any thread count).
Image volume_image(const MacGrid<3>& g, const VolumeRenderParams& p);

}  // namespace lumiflow::euler
