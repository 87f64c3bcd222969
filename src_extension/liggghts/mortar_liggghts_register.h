/* Registration of the mortar fix styles in a LIGGGHTS instance. */

#ifndef MORTAR_LIGGGHTS_REGISTER_H
#define MORTAR_LIGGGHTS_REGISTER_H

namespace LAMMPS_NS {
class LAMMPS;
}

namespace mortar_liggghts {

// Adds the fix styles "mortar" and "MORTAR_BONDS" to the instance's style
// table; call it after constructing the LAMMPS object and before reading
// the input.
void register_styles(LAMMPS_NS::LAMMPS *lmp);

}    // namespace mortar_liggghts

#endif
