/* lmp-mortar: the stock LAMMPS executable plus the mortar styles. */

#include "input.h"
#include "lammps.h"
#include "mortar_register.h"

#include <mpi.h>

#include <cstdlib>
#include <exception>
#include <iostream>

using namespace LAMMPS_NS;

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  try {
    LAMMPS *lmp = new LAMMPS(argc, argv, MPI_COMM_WORLD);
    mortar_register(lmp);
    lmp->input->file();
    delete lmp;
  } catch (std::exception &e) {
    std::cerr << "lmp-mortar: " << e.what() << std::endl;
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return EXIT_SUCCESS;
}
