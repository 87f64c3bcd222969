/* Local array of intact mortar bonds; see fix_mortar_bonds_liggghts.h. */

#include "fix_mortar_bonds_liggghts.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "fix_mortar_liggghts.h"
#include "memory.h"
#include "modify.h"
#include "mortar_history.h"
#include "update.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace mortar_liggghts {

static const int BOND_COLUMNS = mortar::kBondColumns;

FixMortarBonds::FixMortarBonds(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), max_rows(0), rows(NULL)
{
  if (narg != 5)
    error->all(FLERR, "fix MORTAR_BONDS is created by 'fix ID all mortar ... bonds N'");
  nevery = atoi(arg[3]);
  if (nevery <= 0) error->all(FLERR, "fix MORTAR_BONDS: N must be > 0");
  parent = arg[4];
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

void FixMortarBonds::fill_rows()
{
  const int ifix = modify->find_fix(parent.c_str());
  if (ifix < 0 || strcmp(modify->fix[ifix]->style, "mortar") != 0) {
    char msg[256];
    snprintf(msg, sizeof(msg), "fix %s: its fix mortar '%s' is gone", id, parent.c_str());
    error->all(FLERR, msg);
  }
  FixMortar *fix = static_cast<FixMortar *>(modify->fix[ifix]);
  fix->sync();
  const int nlocal = atom->nlocal;
  int count = 0;
  for (int i = 0; i < nlocal; i++) count += fix->bonds_of(i);
  if (count > max_rows) {
    max_rows = count;
    memory->destroy(rows);
    memory->create(rows, max_rows, BOND_COLUMNS, "mortar/bonds:rows");
  }
  double **x = atom->x;
  int *tag = atom->tag;
  int n = 0;
  for (int i = 0; i < nlocal; i++)
    for (int m = 0; m < fix->bonds_of(i); m++) {
      const double *b = fix->slot(i, m);
      int j = atom->map(static_cast<int>(b[FixMortar::PARTNER]));
      if (j < 0) {
        char msg[256];
        snprintf(msg, sizeof(msg), "fix %s: bond atom %d of atom %d missing at step %lld", id,
                 static_cast<int>(b[FixMortar::PARTNER]), tag[i],
                 static_cast<long long>(update->ntimestep));
        error->one(FLERR, msg);
      }
      j = domain->closest_image(i, j);
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
      const int type = static_cast<int>(b[FixMortar::TYPE]);
      const mortar::Springs k =
          fix->springs_of(type, atom->rmass[i], atom->rmass[j], b[FixMortar::R0]);
      mortar::State state;
      state.r0 = b[FixMortar::R0];
      state.us = b[FixMortar::US];
      const mortar::BondCoeff &c = fix->coeff_of(type);
      const mortar::Result law = mortar::evaluate_static(
          dx, dy, mortar::contact_fraction(atom->radius[i], atom->radius[j]), state,
          b + FixMortar::INELASTIC, k, c.strength, c.laws);
      double mid[3] = {x[i][0] + 0.5 * dx, x[i][1] + 0.5 * dy, x[i][2]};
      domain->remap(mid);
      mortar::fill_bond_row(rows[n++], tag[i], tag[j], mid[0], mid[1], law.fn_elastic,
                            law.fs_elastic, type, b + FixMortar::INELASTIC);
    }
  array_local = rows;
  size_local_rows = n;
}

double FixMortarBonds::memory_usage()
{
  return static_cast<double>(max_rows) * BOND_COLUMNS * sizeof(double);
}

}    // namespace mortar_liggghts
