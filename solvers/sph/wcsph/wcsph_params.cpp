#include "sph/wcsph/wcsph_params.h"

#include <cmath>

namespace lumiflow::sph {
namespace {
const std::vector<std::pair<std::string, KernelKind>> kKernels = {
    {"poly6", KernelKind::Poly6}, {"spiky", KernelKind::Spiky}, {"viscosity", KernelKind::Viscosity},
    {"cubic", KernelKind::CubicSpline}, {"wendland", KernelKind::WendlandC2}};
}  // namespace

void WcsphParams::read_fields(ParamReader& r) {
  r.get("dim", dim).get("box_lo", box_lo).get("box_hi", box_hi);
  if (r.has("blocks")) {
    blocks.clear();
    for (ParamReader& b : r.children("blocks")) {
      FluidBlock blk;
      b.require("lo", blk.lo).require("hi", blk.hi).get("velocity", blk.velocity);
      b.finish();
      blocks.push_back(blk);
    }
  }
  r.get("dam_a", dam_a).get("tank_length", tank_length).get("tank_height", tank_height).get("tank_depth", tank_depth);
  r.get("spacing", spacing).get("jitter", jitter).get("h", h).get("rho0", rho0).get("gamma", gamma);
  r.get_enum("pressure_scale", pressure_scale,
             {{"stiffness", PressureScale::Stiffness}, {"sound_speed", PressureScale::SoundSpeed}});
  r.get("stiffness", stiffness).get("sound_speed", sound_speed).get("clamp_negative_pressure", clamp_negative_pressure);
  r.get_enum("density_kernel", density_kernel, kKernels);
  r.get_enum("pressure_kernel", pressure_kernel, kKernels);
  r.get_enum("viscosity_kernel", viscosity_kernel, kKernels);
  r.get_enum("kernel_constants", kernel_constants,
             {{"exact", KernelConstants::Exact}, {"seed", KernelConstants::Seed}, {"seed3d", KernelConstants::Seed3D}});
  r.get("viscosity", viscosity);
  r.get_enum("viscosity_form", viscosity_form, {{"seed", ViscosityForm::Seed}, {"muller", ViscosityForm::Muller}});
  r.get("gravity", gravity);
  r.get_enum("mass_rule", mass_rule, {{"volume", MassRule::Volume}, {"lattice", MassRule::Lattice}});
  r.get("dt", dt).get_enum("time_step", time_step, {{"fixed", TimeStepRule::Fixed}, {"cfl", TimeStepRule::Cfl}});
  r.get("cfl", cfl).get("max_velocity", max_velocity).get("damping", damping);
  r.get_enum("walls", walls,
             {{"clamp", WallModel::Clamp}, {"framework", WallModel::Framework}, {"particles", WallModel::Particles}});
  r.get("restitution", restitution).get("attenuation", attenuation).get("wall_eps", wall_eps);
  r.get_enum("boundary_volume", boundary_volume, {{"lattice", BoundaryVolume::Lattice}, {"akinci", BoundaryVolume::Akinci}});
  r.get("boundary_layers", boundary_layers).get("kinetic_limit", kinetic_limit);
  r.get("reorder_every", reorder_every);
  r.get_enum("reorder_order", reorder_order, {{"morton", ReorderOrder::Morton}, {"cells", ReorderOrder::Cells}});
}

double WcsphParams::pressure_b() const {
  return pressure_scale == PressureScale::Stiffness ? stiffness : rho0 * sound_speed * sound_speed / gamma;
}

WcsphParams resolve_geometry(const WcsphParams& p) {
  if (p.dam_a <= 0.0) return p;
  WcsphParams q = p;
  const std::size_t d = static_cast<std::size_t>(p.dim);
  q.box_lo.assign(d, 0.0);
  q.box_hi = {p.tank_length, p.tank_height};
  FluidBlock col{{0.0, 0.0}, {p.dam_a, 2.0 * p.dam_a}, {0.0, 0.0}};
  if (d == 3) {  // the column spans the tank's depth; the vertical axis is the second
    q.box_hi = {p.tank_length, p.tank_height, p.tank_depth};
    col = {{0.0, 0.0, 0.0}, {p.dam_a, 2.0 * p.dam_a, p.tank_depth}, {0.0, 0.0, 0.0}};
  }
  q.blocks = {col};
  return q;
}

void WcsphParams::validate(const ParamReader& r) const {
  r.check("dim", dim == 2 || dim == 3, "2 or 3");
  const std::size_t d = static_cast<std::size_t>(dim);
  r.check("spacing", spacing > 0, "a positive particle spacing in metres");
  r.check("h", h > 0, "a positive support radius in metres");
  r.check("h", h >= spacing, "a support radius at least the particle spacing");
  r.check("rho0", rho0 > 0, "a positive rest density");
  r.check("gamma", gamma >= 1, "an exponent of at least 1");
  r.check("dt", dt > 0, "a positive time step in seconds");
  r.check("cfl", cfl > 0 && cfl <= 1, "a CFL number in (0, 1]");
  r.check("jitter", jitter >= 0 && jitter <= 1, "a jitter in [0, 1] spacings");
  r.check("viscosity", viscosity >= 0, "a non-negative viscosity");
  r.check("restitution", restitution >= 0 && restitution <= 1, "a restitution in [0, 1]");
  r.check("attenuation", attenuation >= 0 && attenuation <= 1, "an attenuation in [0, 1]");
  r.check("wall_eps", wall_eps >= 0, "a non-negative wall offset");
  r.check("boundary_layers", boundary_layers >= 0, "a non-negative number of layers");
  r.check("damping", damping >= 0, "a non-negative drag rate in 1/s");
  r.check("max_velocity", max_velocity >= 0, "a non-negative velocity clamp (0 = off)");
  r.check("kinetic_limit", kinetic_limit > 1, "a factor above 1");
  r.check("reorder_every", reorder_every >= 0, "a non-negative number of steps (0 = off)");
  r.check("gravity", gravity.size() == d, "a vector of dim components");
  if (pressure_scale == PressureScale::Stiffness) r.check("stiffness", stiffness > 0, "a positive stiffness B in Pa");
  else r.check("sound_speed", sound_speed > 0, "a positive speed of sound in m/s");
  if (dam_a > 0) {
    r.check("tank_length", tank_length >= 6 * dam_a * (1 - 1e-12), "a tank at least 6 dam_a long");
    r.check("tank_height", tank_height >= 2 * dam_a * (1 - 1e-12), "a tank at least as high as the column (2 dam_a)");
    if (dim == 3) r.check("tank_depth", tank_depth > 0, "a positive tank depth");
    r.check("dam_a", dam_a >= 2 * spacing, "a column at least two particles wide");
    return;
  }
  r.check("box_lo", box_lo.size() == d, "a corner of dim components");
  r.check("box_hi", box_hi.size() == d, "a corner of dim components");
  for (std::size_t a = 0; a < d; ++a) r.check("box_hi", box_hi[a] > box_lo[a], "box_hi above box_lo on every axis");
  r.check("blocks", !blocks.empty(), "at least one fluid block");
  for (const FluidBlock& b : blocks) {
    r.check("blocks", b.lo.size() == d && b.hi.size() == d && (b.velocity.empty() || b.velocity.size() == d),
            "blocks whose lo, hi, velocity have dim components");
    for (std::size_t a = 0; a < d; ++a) {
      r.check("blocks", b.hi[a] - b.lo[a] >= spacing, "blocks at least one spacing wide on every axis");
      r.check("blocks", b.lo[a] >= box_lo[a] && b.hi[a] <= box_hi[a], "fluid blocks inside the container (box_lo..box_hi)");
    }
  }
}

}  // namespace lumiflow::sph
