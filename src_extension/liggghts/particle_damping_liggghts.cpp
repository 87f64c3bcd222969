/* The common part of the LIGGGHTS damping fixes: see
   particle_damping_liggghts.h. */

#include "particle_damping_liggghts.h"

#include "atom.h"
#include "error.h"
#include "input.h"
#include "variable.h"

#include <cmath>
#include <cstdlib>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace mortar_liggghts {

using Style = mortar::DampingScaleSpec::Style;

void DampingScale::parse(const std::vector<std::string> &args, const std::string &where)
{
  try {
    spec = mortar::parse_damping_scale(args, atom->ntypes, where);
  } catch (mortar::InputError &e) {
    error->all(FLERR, e.what());
  }
  init(where);
}

void DampingScale::init(const std::string &where)
{
  if (spec.style != Style::variable) return;
  std::vector<char> name(spec.variable.begin(), spec.variable.end());
  name.push_back('\0');
  ivariable = input->variable->find(name.data());
  if (ivariable < 0)
    error->all(FLERR, (where + ": scale variable " + spec.variable + " does not exist").c_str());
  if (!input->variable->atomstyle(ivariable))
    error->all(FLERR, (where + ": scale variable " + spec.variable +
                       " is not an atom-style variable").c_str());
}

void DampingScale::compute(int igroup)
{
  if (spec.style != Style::variable) return;
  per_atom.resize(atom->nmax);
  input->variable->compute_atom(ivariable, igroup, per_atom.data(), 1, 0);
}

double DampingScale::of(int i) const
{
  if (spec.style == Style::type) return spec.by_type[atom->type[i]];
  if (spec.style == Style::variable) return per_atom[i];
  return 1.0;
}

/* ---------------------------------------------------------------------- */

FixParticleDamping::FixParticleDamping(LAMMPS *lmp, int narg, char **arg, int ncoeff,
                                       const char *usage) :
    Fix(lmp, narg, arg), where(std::string("fix ") + arg[0] + " " + arg[2]), scale(lmp)
{
  if (narg < 3 + ncoeff) error->all(FLERR, (where + ": expected '" + usage + "'").c_str());
  if (!atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, (where + " needs per-atom omega and torque (atom_style sphere)").c_str());
  for (int k = 0; k < ncoeff; k++) {
    char *end = NULL;
    const double v = strtod(arg[3 + k], &end);
    if (end == arg[3 + k] || *end != '\0' || !std::isfinite(v))
      error->all(FLERR, (where + ": expected a number, got '" + arg[3 + k] + "'").c_str());
    coeff.push_back(v);
  }
  scale.parse(std::vector<std::string>(arg + 3 + ncoeff, arg + narg), where);
}

int FixParticleDamping::setmask()
{
  return POST_FORCE | MIN_POST_FORCE;
}

void FixParticleDamping::init()
{
  scale.init(where);
}

/* ---------------------------------------------------------------------- */

}    // namespace mortar_liggghts
