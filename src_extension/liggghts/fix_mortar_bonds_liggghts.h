/* Local array of the intact mortar bonds, refreshed every N steps:
   [1] id1 [2] id2 [3] xmid [4] ymid [5] fn [6] fs [7] type
   (elastic spring forces, fn > 0 tension). Created by
   'fix ID all mortar ... bonds N' as fix ID_bonds (style MORTAR_BONDS),
   as in the LAMMPS adapter. */

#ifndef MORTAR_FIX_MORTAR_BONDS_LIGGGHTS_H
#define MORTAR_FIX_MORTAR_BONDS_LIGGGHTS_H

#include "fix.h"

#include <string>

namespace mortar_liggghts {

class FixMortarBonds : public LAMMPS_NS::Fix {
 public:
  FixMortarBonds(LAMMPS_NS::LAMMPS *, int, char **);
  ~FixMortarBonds();
  int setmask();
  void setup(int);
  void end_of_step();
  double memory_usage();

 private:
  std::string parent;
  int max_rows;
  double **rows;
  void fill_rows();
};

}    // namespace mortar_liggghts

#endif
