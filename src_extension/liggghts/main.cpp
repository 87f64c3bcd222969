/* liggghts-mortar: the stock LIGGGHTS command line (-in, -var, -log,
   -screen, -echo, ...) plus the fix styles of the mortar model. */

#include "input.h"
#include "lammps.h"
#include "mortar_liggghts_register.h"

#include <mpi.h>

#include <cstdlib>

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  LAMMPS_NS::LAMMPS *lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
  mortar_liggghts::register_styles(lmp);
  lmp->input->file();
  delete lmp;
  MPI_Finalize();
  return EXIT_SUCCESS;
}
