/* Internal fix created by `fix ID all mortar ... bonds N` as ID_bonds:
   its local array lists the intact mortar bonds every N steps (the seed's
   spring-location and normal-force pictures). Not meant to be defined by
   hand; fix mortar owns it. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(MORTAR_BONDS,FixMortarBonds);
// clang-format on
#else

#ifndef LMP_FIX_MORTAR_BONDS_H
#define LMP_FIX_MORTAR_BONDS_H

#include "fix.h"

namespace LAMMPS_NS {

class FixMortarBonds : public Fix {
 public:
  FixMortarBonds(class LAMMPS *, int, char **);
  ~FixMortarBonds() override;
  int setmask() override;
  void setup(int) override;
  void end_of_step() override;
  double memory_usage() override;

 private:
  int max_rows;
  double **rows;
  void fill_rows();
};

}    // namespace LAMMPS_NS

#endif
#endif
