/* Adds the extension's styles to a LAMMPS instance (no PLUGIN package
   needed): call right after the instance is created. */
#ifndef MORTAR_REGISTER_H
#define MORTAR_REGISTER_H

extern "C" {
// `lammps_handle` is a LAMMPS_NS::LAMMPS * (the handle of the C library
// interface and of python3-lammps's lammps().lmp). Returns the number of
// styles added.
int mortar_register(void *lammps_handle);
}

#endif
