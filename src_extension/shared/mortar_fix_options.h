// The keywords of `fix ID all mortar keyword value ...`, parsed and
// validated the same way for both engines. Engine-specific keywords
// (LAMMPS: data; LIGGGHTS: bondtypes) are parsed here too, each accepted
// only by the engine that names it. Engine-independent: plain C++.
#ifndef MORTAR_FIX_OPTIONS_H
#define MORTAR_FIX_OPTIONS_H

#include "mortar_coeff.h"    // InputError

#include <cerrno>
#include <cstdlib>
#include <string>
#include <vector>

namespace mortar {

enum class DtCheck { off, warn, error };

struct FixOptions {
  DtCheck dtcheck = DtCheck::warn;
  std::string log;          // breakage log, empty = none
  bool append = false;
  int breaks_every = 0;     // local array of breaks every N steps (0 = none)
  int bonds_every = 0;      // ID_bonds listing every N steps (0 = none)
  int check_every = 100;    // non-finite check every N steps (0 = off)
  bool data = false;        // LAMMPS: the MortarHistory data-file section
  int bondtypes = 1;        // LIGGGHTS: number of bond types
};

namespace detail {

inline long whole_number(const std::string &where, const std::string &key,
                         const std::string &text, long lo, long hi, const char *what)
{
  const char *begin = text.c_str();
  char *end = nullptr;
  errno = 0;
  const long v = std::strtol(begin, &end, 10);
  if (end == begin || *end != '\0' || errno != 0 || v < lo || v > hi)
    throw InputError(where + ": " + key + " " + what + ", got '" + text + "'");
  return v;
}

inline bool yes_no(const std::string &where, const std::string &key, const std::string &text)
{
  if (text == "yes") return true;
  if (text == "no") return false;
  throw InputError(where + ": " + key + " must be yes or no, got '" + text + "'");
}

}    // namespace detail

// `args`: the words after `fix ID group mortar`; `extra`: the engine's own
// keywords among "data", "bondtypes"; `hint`: appended to the message of an
// unknown keyword. Throws InputError.
inline FixOptions parse_fix_options(const std::vector<std::string> &args, const std::string &where,
                                    const std::vector<std::string> &extra,
                                    const std::string &hint = "")
{
  auto allowed = [&](const std::string &key) {
    for (const std::string &e : extra)
      if (e == key) return true;
    return false;
  };
  FixOptions o;
  constexpr long most = 1000000000L;
  for (size_t a = 0; a < args.size(); a += 2) {
    const std::string &key = args[a];
    if (a + 1 >= args.size()) throw InputError(where + ": keyword '" + key + "' needs a value");
    const std::string &val = args[a + 1];
    if (key == "dtcheck") {
      if (val == "warn") o.dtcheck = DtCheck::warn;
      else if (val == "error") o.dtcheck = DtCheck::error;
      else if (val == "off") o.dtcheck = DtCheck::off;
      else throw InputError(where + ": dtcheck must be warn, error or off, got '" + val + "'");
    } else if (key == "log") {
      o.log = val;
    } else if (key == "append") {
      o.append = detail::yes_no(where, key, val);
    } else if (key == "breaks" || key == "bonds") {
      (key == "breaks" ? o.breaks_every : o.bonds_every) = static_cast<int>(
          detail::whole_number(where, key, val, 1, most, "needs a positive number of steps"));
    } else if (key == "check") {
      o.check_every = static_cast<int>(detail::whole_number(
          where, key, val, 0, most, "needs a number of steps >= 0 (0 = off)"));
    } else if (key == "data" && allowed(key)) {
      o.data = detail::yes_no(where, key, val);
    } else if (key == "bondtypes" && allowed(key)) {
      o.bondtypes = static_cast<int>(
          detail::whole_number(where, key, val, 1, 1000, "must be an integer from 1 to 1000"));
    } else {
      std::string expected = "dtcheck, log, append, breaks, bonds, check";
      for (const std::string &e : extra) expected += ", " + e;
      throw InputError(where + ": unknown keyword '" + key + "' (expected " + expected + ")" + hint);
    }
  }
  return o;
}

}    // namespace mortar

#endif
