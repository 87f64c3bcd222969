/* LIGGGHTS registers its fix styles at compile time in the private map
   Modify::fix_map (style name -> creator). An explicit template
   instantiation may name a private member ([temp.explicit]: the usual
   access checking rules do not apply to names used to specify explicit
   instantiations), which gives a pointer to that member without
   modifying or rebuilding LIGGGHTS. The creators added here are ordinary
   functions that construct the fix. */

#include "mortar_liggghts_register.h"

#include "fix_damping_cundall_liggghts.h"
#include "fix_mortar_bonds_liggghts.h"
#include "fix_mortar_history_liggghts.h"
#include "fix_viscous_sphere_liggghts.h"
#include "fix_mortar_liggghts.h"
#include "lammps.h"
#include "modify.h"

#include <map>
#include <string>

namespace {

typedef LAMMPS_NS::Fix *(*FixCreator)(LAMMPS_NS::LAMMPS *, int, char **);
typedef std::map<std::string, FixCreator> FixMap;

// Tag type whose friend function returns the member pointer.
struct FixMapMember {
  typedef FixMap *LAMMPS_NS::Modify::*type;
  friend type member_of(FixMapMember);
};

template <typename Tag, typename Tag::type Member> struct Expose {
  friend typename Tag::type member_of(Tag) { return Member; }
};

template struct Expose<FixMapMember, &LAMMPS_NS::Modify::fix_map>;

template <typename T> LAMMPS_NS::Fix *create(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg)
{
  return new T(lmp, narg, arg);
}

}    // namespace

namespace mortar_liggghts {

void register_styles(LAMMPS_NS::LAMMPS *lmp)
{
  FixMap *map = lmp->modify->*member_of(FixMapMember());
  (*map)["mortar"] = &create<FixMortar>;
  (*map)["MORTAR_BONDS"] = &create<FixMortarBonds>;
  (*map)["MORTAR_HISTORY"] = &create<FixMortarHistory>;
  // the particle damping of the seed's eqs (1)-(2), where LIGGGHTS lacks it
  if (map->find("viscous/sphere") == map->end()) (*map)["viscous/sphere"] = &create<FixViscousSphere>;
  if (map->find("damping/cundall") == map->end())
    (*map)["damping/cundall"] = &create<FixDampingCundall>;
}

}    // namespace mortar_liggghts
