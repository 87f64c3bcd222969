/* The `scale` keyword of the damping fixes: see damping_scale.h. The
   keywords are parsed by src_extension/shared/mortar_damping_scale.h. */

#include "damping_scale.h"

#include "atom.h"
#include "error.h"
#include "input.h"
#include "variable.h"

using namespace LAMMPS_NS;
using namespace FixConst;
using Style = mortar::DampingScaleSpec::Style;

void DampingScale::parse(int narg, char **arg, int first)
{
  try {
    spec = mortar::parse_damping_scale(std::vector<std::string>(arg + first, arg + narg),
                                       atom->ntypes, "fix " + name);
  } catch (mortar::InputError &e) {
    error->all(FLERR, e.what());
  }
  init();
}

void DampingScale::init()
{
  if (spec.style != Style::variable) return;
  ivariable = input->variable->find(spec.variable.c_str());
  if (ivariable < 0)
    error->all(FLERR, "fix {}: scale variable {} does not exist", name, spec.variable);
  if (!input->variable->atomstyle(ivariable))
    error->all(FLERR, "fix {}: scale variable {} is not an atom-style variable", name,
               spec.variable);
}

void DampingScale::compute(int igroup)
{
  if (spec.style != Style::variable) return;
  per_atom.resize(atom->nmax);
  input->variable->compute_atom(ivariable, igroup, per_atom.data(), 1, 0);
}

double DampingScale::of(int i) const
{
  switch (spec.style) {
    case Style::type: return spec.by_type[atom->type[i]];
    case Style::variable: return per_atom[i];
    default: return 1.0;
  }
}

int MortarParticleDamping::setmask()
{
  return POST_FORCE | MIN_POST_FORCE;
}
