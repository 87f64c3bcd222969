/* Version shims: the few LAMMPS calls whose name or form changed between
   the LAMMPS versions this extension builds against (29Sep2021, Debian 12;
   4Feb2025, Debian 13).  Every call site uses mortar_compat::..., so that the
   adapter's code is the same for both versions.

   Keyed on MORTAR_LAMMPS_VERSION (YYYYMMDD of the headers' LAMMPS_VERSION,
   defined by CMakeLists.txt after it checked the headers against the
   library).  The switch points are the first LAMMPS releases with the new
   form (only 29Sep2021 and 4Feb2025 are built and tested here):
     - Modify::find_fix_by_style(const char *) (index of the first fix whose
       style matches a regex, or -1) has the successor
       Modify::get_fix_by_style(const std::string &) (vector of all matching
       fixes) from 27Oct2021 on (lammps/lammps PR 3001); the old one is gone
       in 4Feb2025;
     - Comm::forward_comm_fix(Fix *) / reverse_comm_fix(Fix *) became the
       overloads Comm::forward_comm(Fix *) / reverse_comm(Fix *) in 24Mar2022
       (lammps/lammps PR 3148, no backward compatibility). */

#ifndef MORTAR_LAMMPS_COMPAT_H
#define MORTAR_LAMMPS_COMPAT_H

#include "comm.h"
#include "fix.h"
#include "modify.h"

#ifndef MORTAR_LAMMPS_VERSION
#error "MORTAR_LAMMPS_VERSION (YYYYMMDD of the LAMMPS headers) is not defined: build with the project's CMakeLists.txt"
#endif

#define MORTAR_LAMMPS_HAS_GET_FIX_BY_STYLE (MORTAR_LAMMPS_VERSION >= 20211027)
#define MORTAR_LAMMPS_HAS_COMM_OVERLOADS (MORTAR_LAMMPS_VERSION >= 20220324)

namespace mortar_compat {

// Index in modify->fix of the first fix whose style matches the regex
// `style` (LAMMPS's utils::strmatch syntax, e.g. "^mortar$"), or -1.
inline int find_fix_by_style(LAMMPS_NS::Modify *modify, const char *style)
{
#if MORTAR_LAMMPS_HAS_GET_FIX_BY_STYLE
  const auto fixes = modify->get_fix_by_style(style);
  if (fixes.empty()) return -1;
  for (int i = 0; i < modify->nfix; i++)
    if (modify->fix[i] == fixes.front()) return i;
  return -1;
#else
  return modify->find_fix_by_style(style);
#endif
}

// Forward communication of a fix's per-atom data (pack/unpack_forward_comm).
inline void forward_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Fix *fix)
{
#if MORTAR_LAMMPS_HAS_COMM_OVERLOADS
  comm->forward_comm(fix);
#else
  comm->forward_comm_fix(fix);
#endif
}

// Reverse communication of a fix's per-atom data (pack/unpack_reverse_comm).
inline void reverse_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Fix *fix)
{
#if MORTAR_LAMMPS_HAS_COMM_OVERLOADS
  comm->reverse_comm(fix);
#else
  comm->reverse_comm_fix(fix);
#endif
}

}    // namespace mortar_compat

#endif
