/* Style registration: at run time through the engine's style maps (for
   lmp-mortar and python3-lammps), or as a PLUGIN-package plugin. */

#include "mortar_register.h"

#include "bond_mortar.h"
#include "fix_mortar.h"
#include "fix_mortar_bonds.h"
#include "fix_damping_cundall.h"
#include "fix_mortar_history.h"
#include "fix_viscous_sphere.h"
#include "force.h"
#include "lammps.h"
#include "lammpsplugin.h"
#include "modify.h"
#include "version.h"

using namespace LAMMPS_NS;

namespace {

Bond *create_bond_mortar(LAMMPS *lmp) { return new BondMortar(lmp); }

template <class F> Fix *create_fix(LAMMPS *lmp, int narg, char **arg)
{
  return new F(lmp, narg, arg);
}

void *plugin_bond_mortar(void *lmp) { return new BondMortar(static_cast<LAMMPS *>(lmp)); }

template <class F> void *plugin_fix(void *lmp, int narg, char **arg)
{
  return new F(static_cast<LAMMPS *>(lmp), narg, arg);
}

// The particle-damping fixes the engine lacks (Debian 12's LAMMPS has
// neither, 4Feb2025 has damping/cundall in GRANULAR): theirs wins.
bool engine_has_fix(LAMMPS *lmp, const char *style)
{
  return lmp->modify->fix_map->find(style) != lmp->modify->fix_map->end();
}

}    // namespace

extern "C" int mortar_register(void *lammps_handle)
{
  LAMMPS *lmp = static_cast<LAMMPS *>(lammps_handle);
  (*lmp->force->bond_map)["mortar"] = &create_bond_mortar;
  (*lmp->modify->fix_map)["mortar"] = &create_fix<FixMortar>;
  (*lmp->modify->fix_map)["MORTAR_BONDS"] = &create_fix<FixMortarBonds>;
  (*lmp->modify->fix_map)["MORTAR_HISTORY"] = &create_fix<FixMortarHistory>;
  int registered = 4;
  if (!engine_has_fix(lmp, "viscous/sphere")) {
    (*lmp->modify->fix_map)["viscous/sphere"] = &create_fix<MortarFixViscousSphere>;
    registered++;
  }
  if (!engine_has_fix(lmp, "damping/cundall")) {
    (*lmp->modify->fix_map)["damping/cundall"] = &create_fix<MortarFixDampingCundall>;
    registered++;
  }
  return registered;
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto reg = reinterpret_cast<lammpsplugin_regfunc>(regfunc);
  lammpsplugin_t plugin;

  plugin.version = LAMMPS_VERSION;
  plugin.style = "bond";
  plugin.name = "mortar";
  plugin.info = "breakable 2D mortar springs (modified DEM)";
  plugin.author = "mortar extension";
  plugin.creator.v1 = &plugin_bond_mortar;
  plugin.handle = handle;
  reg(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "mortar";
  plugin.info = "history, breakage log and dt check of bond_style mortar";
  plugin.creator.v2 = &plugin_fix<FixMortar>;
  reg(&plugin, lmp);

  plugin.name = "MORTAR_BONDS";
  plugin.info = "local array of intact mortar bonds (created by fix mortar)";
  plugin.creator.v2 = &plugin_fix<FixMortarBonds>;
  reg(&plugin, lmp);

  plugin.name = "MORTAR_HISTORY";
  plugin.info = "history of the mortar bonds (created by bond_style mortar and fix mortar)";
  plugin.creator.v2 = &plugin_fix<FixMortarHistory>;
  reg(&plugin, lmp);

  LAMMPS *engine = static_cast<LAMMPS *>(lmp);
  if (!engine_has_fix(engine, "viscous/sphere")) {
    plugin.name = "viscous/sphere";
    plugin.info = "rotational viscous damping, torque = -gamma omega";
    plugin.creator.v2 = &plugin_fix<MortarFixViscousSphere>;
    reg(&plugin, lmp);
  }
  if (!engine_has_fix(engine, "damping/cundall")) {
    plugin.name = "damping/cundall";
    plugin.info = "Cundall's local non-viscous damping of forces and torques";
    plugin.creator.v2 = &plugin_fix<MortarFixDampingCundall>;
    reg(&plugin, lmp);
  }
}
