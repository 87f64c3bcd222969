/* Local array of intact mortar bonds; see fix_mortar_bonds.h. */

#include "fix_mortar_bonds.h"

#include "atom.h"
#include "bond_mortar.h"
#include "domain.h"
#include "error.h"
#include "fix_mortar.h"
#include "force.h"
#include "lammps_compat.h"
#include "memory.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr int BOND_COLUMNS = 7;

FixMortarBonds::FixMortarBonds(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), max_rows(0), rows(nullptr)
{
  if (narg != 5) error->all(FLERR, "fix {} MORTAR_BONDS is created by 'fix ... mortar bonds N'", id);
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery <= 0) error->all(FLERR, "fix {} MORTAR_BONDS: N must be > 0", id);
  local_flag = 1;
  size_local_cols = BOND_COLUMNS;
  size_local_rows = 0;
  local_freq = nevery;
}

FixMortarBonds::~FixMortarBonds()
{
  memory->destroy(rows);
}

int FixMortarBonds::setmask()
{
  return END_OF_STEP;
}

void FixMortarBonds::setup(int)
{
  fill_rows();
}

void FixMortarBonds::end_of_step()
{
  fill_rows();
}

/* One row per intact bond owned by this rank: id1 id2 xmid ymid fn fs type,
   with the spring forces (elastic parts, the ones the failure criteria use). */

void FixMortarBonds::fill_rows()
{
  if (!force->bond || strcmp(force->bond_style, "mortar") != 0)
    error->all(FLERR, "fix {} needs bond_style mortar", id);
  const BondMortar *bond = static_cast<BondMortar *>(force->bond);
  const int ifix = mortar_compat::find_fix_by_style(modify, "^mortar$");
  if (ifix < 0) error->all(FLERR, "fix {} needs fix mortar", id);
  FixMortar *history = static_cast<FixMortar *>(modify->fix[ifix]);
  history->sync_history();

  const int nlocal = atom->nlocal;
  int count = 0;
  for (int i = 0; i < nlocal; i++)
    for (int m = 0; m < atom->num_bond[i]; m++)
      if (atom->bond_type[i][m] > 0) count++;
  if (count > max_rows) {
    max_rows = count;
    memory->destroy(rows);
    memory->create(rows, max_rows, BOND_COLUMNS, "mortar/bonds:rows");
  }

  double **x = atom->x;
  tagint *tag = atom->tag;
  int n = 0;
  for (int i = 0; i < nlocal; i++)
    for (int m = 0; m < atom->num_bond[i]; m++) {
      const int type = atom->bond_type[i][m];
      if (type <= 0) continue;
      int j = atom->map(atom->bond_atom[i][m]);
      if (j < 0)
        error->one(FLERR, "fix {}: bond atom {} of atom {} missing at step {}", id,
                   atom->bond_atom[i][m], tag[i], update->ntimestep);
      j = domain->closest_image(i, j);
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
      const double r = sqrt(dx * dx + dy * dy);
      const double *h = history->history(i, m);
      const bool seen = h[FixMortar::PARTNER] == static_cast<double>(tag[j]);
      const double r0 = seen ? h[FixMortar::R0] : r;
      const mortar::Springs k = bond->springs_of(type, i, j, r0);
      double mid[3] = {x[i][0] + 0.5 * dx, x[i][1] + 0.5 * dy, x[i][2]};
      domain->remap(mid);
      double *row = rows[n++];
      row[0] = tag[i];
      row[1] = tag[j];
      row[2] = mid[0];
      row[3] = mid[1];
      row[4] = k.kn * (r - r0);
      row[5] = seen ? -k.ks * h[FixMortar::US] : 0.0;
      row[6] = type;
    }
  array_local = rows;
  size_local_rows = n;
}

double FixMortarBonds::memory_usage()
{
  return static_cast<double>(max_rows) * BOND_COLUMNS * sizeof(double);
}
