/* Local array of intact mortar bonds; see fix_mortar_bonds.h. */

#include "fix_mortar_bonds.h"

#include "atom.h"
#include "bond_mortar.h"
#include "fix_mortar_history.h"
#include "mortar_history.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr int BOND_COLUMNS = mortar::kBondColumns;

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

/* One row per intact bond owned by this rank: id1 id2 xmid ymid fn fs type
   n1 n2 s1 s2, with the spring forces (elastic parts, the ones the failure
   criteria use) and the inelastic history (mortar::kBondColumns). */

void FixMortarBonds::fill_rows()
{
  if (!force->bond || strcmp(force->bond_style, "mortar") != 0)
    error->all(FLERR, "fix {} needs bond_style mortar", id);
  BondMortar *bond = static_cast<BondMortar *>(force->bond);
  FixMortarHistory *history = FixMortarHistory::instance(lmp);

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
      const mortar::Result state = bond->state_of(i, m, j);
      double mid[3] = {0.5 * (x[i][0] + x[j][0]), 0.5 * (x[i][1] + x[j][1]), x[i][2]};
      domain->remap(mid);
      const double *rec = history->record(i, m);
      const double none[mortar::kInelasticValues] = {0.0, 0.0, 0.0, 0.0};
      const bool seen = rec[mortar::PARTNER] == static_cast<double>(tag[j]);
      mortar::fill_bond_row(rows[n++], tag[i], tag[j], mid[0], mid[1], state.fn_elastic,
                            state.fs_elastic, type, seen ? rec + mortar::INELASTIC : none);
    }
  array_local = rows;
  size_local_rows = n;
}

double FixMortarBonds::memory_usage()
{
  return static_cast<double>(max_rows) * BOND_COLUMNS * sizeof(double);
}
