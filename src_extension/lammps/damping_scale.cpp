/* The `scale` keyword of the damping fixes: see damping_scale.h. */

#include "damping_scale.h"

#include "atom.h"
#include "error.h"
#include "input.h"
#include "utils.h"
#include "variable.h"

#include <cstring>

using namespace LAMMPS_NS;

void DampingScale::parse(int narg, char **arg, int first)
{
  for (int iarg = first; iarg < narg;) {
    if (strcmp(arg[iarg], "scale") != 0)
      error->all(FLERR, "fix {}: unknown keyword '{}' (expected scale)", name, arg[iarg]);
    if (iarg + 1 >= narg)
      error->all(FLERR, "fix {}: scale needs 'type ratio' or 'v_name'", name);
    if (utils::strmatch(arg[iarg + 1], "^v_")) {
      if (style != Style::none)
        error->all(FLERR, "fix {}: use one style of scale, by type or by variable", name);
      variable = arg[iarg + 1] + 2;
      style = Style::variable;
      init();
      iarg += 2;
      continue;
    }
    if (style == Style::variable)
      error->all(FLERR, "fix {}: use one style of scale, by type or by variable", name);
    if (iarg + 2 >= narg) error->all(FLERR, "fix {}: scale needs 'type ratio'", name);
    const int type = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
    const double ratio = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
    if (type < 1 || type > atom->ntypes)
      error->all(FLERR, "fix {}: scale atom type {} is not in 1..{}", name, type, atom->ntypes);
    if (!(ratio >= 0.0))
      error->all(FLERR, "fix {}: scale ratio must be >= 0, got {}", name, arg[iarg + 2]);
    if (by_type.empty()) by_type.assign(atom->ntypes + 1, 1.0);
    by_type[type] = ratio;
    style = Style::type;
    iarg += 3;
  }
}

void DampingScale::init()
{
  if (style != Style::variable) return;
  ivariable = input->variable->find(variable.c_str());
  if (ivariable < 0)
    error->all(FLERR, "fix {}: scale variable {} does not exist", name, variable);
  if (!input->variable->atomstyle(ivariable))
    error->all(FLERR, "fix {}: scale variable {} is not an atom-style variable", name, variable);
}

void DampingScale::compute(int igroup)
{
  if (style != Style::variable) return;
  per_atom.resize(atom->nmax);
  input->variable->compute_atom(ivariable, igroup, per_atom.data(), 1, 0);
}

double DampingScale::of(int i) const
{
  switch (style) {
    case Style::type: return by_type[atom->type[i]];
    case Style::variable: return per_atom[i];
    default: return 1.0;
  }
}
