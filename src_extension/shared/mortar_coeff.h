// The coefficients of one mortar bond type, as `bond_coeff N keyword value
// ...` gives them (LAMMPS's bond_coeff mortar, LIGGGHTS's fix_modify ID
// bond_coeff): parsing and validation with the same messages in both
// engines, the per-bond spring and dashpot constants derived from them, and
// their text and binary forms for data and restart files.
// Engine-independent: plain C++, no engine types.
#ifndef MORTAR_COEFF_H
#define MORTAR_COEFF_H

#include "mortar_law.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace mortar {

// Bad input to a mortar command; the message says what is wrong. Engines
// turn it into their own error (error->all in LAMMPS and LIGGGHTS).
struct InputError : std::runtime_error {
  explicit InputError(const std::string &what) : std::runtime_error(what) {}
};

struct BondCoeff {
  bool set = false;
  bool speeds = false;    // springs from wave speeds vp/vs (per bond) instead of kn/ks
  double kn = 0.0, ks = 0.0;    // force/distance
  double vp = 0.0, vs = 0.0;    // distance/time
  double damp = 0.0;            // critical damping ratio of the dashpots
  Strength strength;
};

// The keywords bond_coeff accepts, for the messages.
constexpr const char *kCoeffKeywords = "kn ks vp vs tension cohesion friction damp";
constexpr int kCoeffDoubles = 10;    // size of the binary form (pack_coeff)

inline std::string number_text(double v)
{
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

namespace detail {

inline double parse_value(const std::string &where, const std::string &key,
                          const std::string &text)
{
  if (text == "inf" || text == "INF") return kInfinity;
  const char *begin = text.c_str();
  char *end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0')
    throw InputError(where + ": value of " + key + " must be a number, got '" + text + "'");
  return v;
}

}    // namespace detail

// Parse the keyword/value pairs that follow the bond type. `where` names
// the command in the messages ("bond_coeff mortar", "fix_modify m
// bond_coeff"). Throws InputError.
inline BondCoeff parse_bond_coeff(const std::vector<std::string> &args, const std::string &where)
{
  if (args.empty() || args.size() % 2 != 0)
    throw InputError(where + ": expected 'N keyword value ...' with a value after each keyword (" +
                     std::to_string(args.size()) + " words after the bond type)");
  BondCoeff c;
  double kn = -1, ks = -1, vp = -1, vs = -1;
  std::vector<std::string> seen;
  for (size_t a = 0; a < args.size(); a += 2) {
    const std::string &key = args[a], &text = args[a + 1];
    for (const std::string &s : seen)
      if (s == key)
        throw InputError(where + ": keyword '" + key + "' is given twice; give each keyword once");
    seen.push_back(key);
    const double v = detail::parse_value(where, key, text);
    const bool finite = std::isfinite(v);
    if (key == "kn" || key == "ks" || key == "vp" || key == "vs") {
      if (!(v > 0.0) || !finite)
        throw InputError(where + ": " + key + " must be a finite number > 0, got " + text);
      (key == "kn" ? kn : key == "ks" ? ks : key == "vp" ? vp : vs) = v;
    } else if (key == "tension" || key == "cohesion") {
      if (!(v >= 0.0))
        throw InputError(where + ": " + key + " must be >= 0 or inf, got " + text);
      (key == "tension" ? c.strength.tension : c.strength.cohesion) = v;
    } else if (key == "friction" || key == "damp") {
      if (!(v >= 0.0) || !finite)
        throw InputError(where + ": " + key + " must be a finite number >= 0, got " + text);
      (key == "friction" ? c.strength.friction : c.damp) = v;
    } else {
      throw InputError(where + ": unknown keyword '" + key + "' (expected " + kCoeffKeywords +
                       ")");
    }
  }
  const bool springs = kn > 0 || ks > 0;
  const bool speeds = vp > 0 || vs > 0;
  if (springs && speeds)
    throw InputError(where + ": give either 'kn K ks K' or 'vp V vs V', not both");
  if (springs && (kn < 0 || ks < 0)) throw InputError(where + ": kn and ks must be given together");
  if (speeds && (vp < 0 || vs < 0)) throw InputError(where + ": vp and vs must be given together");
  if (!springs && !speeds)
    throw InputError(where + ": a stiffness pair is required: 'kn K ks K' or 'vp V vs V'");
  c.set = true;
  c.speeds = speeds;
  c.kn = springs ? kn : 0.0;
  c.ks = springs ? ks : 0.0;
  c.vp = speeds ? vp : 0.0;
  c.vs = speeds ? vs : 0.0;
  return c;
}

// Spring and dashpot constants of one bond of this type between discs of
// masses mi, mj with reference length r0 (wave speeds: the 1D-chain
// relation, docs/theory.md; dashpots: the fraction `damp` of the critical
// damping of the two-body mode).
inline Springs springs_for(const BondCoeff &c, double mi, double mj, double r0)
{
  Springs k;
  if (c.speeds) {
    k.kn = stiffness_from_speed(c.vp, mi, mj, r0);
    k.ks = stiffness_from_speed(c.vs, mi, mj, r0);
  } else {
    k.kn = c.kn;
    k.ks = c.ks;
  }
  if (c.damp > 0.0) {
    k.cn = dashpot(c.damp, k.kn, mi, mj);
    k.cs = dashpot(c.damp, k.ks, mi, mj);
  }
  return k;
}

// The keywords that give this type back to parse_bond_coeff (data files).
inline std::string coeff_text(const BondCoeff &c)
{
  std::string s = c.speeds ? "vp " + number_text(c.vp) + " vs " + number_text(c.vs)
                           : "kn " + number_text(c.kn) + " ks " + number_text(c.ks);
  s += " tension " + number_text(c.strength.tension) + " cohesion " +
       number_text(c.strength.cohesion) + " friction " + number_text(c.strength.friction) +
       " damp " + number_text(c.damp);
  return s;
}

// Binary form for restart files: kCoeffDoubles values.
inline void pack_coeff(const BondCoeff &c, double *out)
{
  const double v[kCoeffDoubles] = {c.set ? 1.0 : 0.0, c.speeds ? 1.0 : 0.0, c.kn,
                                   c.ks,  c.vp,  c.vs,  c.damp,
                                   c.strength.tension, c.strength.cohesion, c.strength.friction};
  for (int k = 0; k < kCoeffDoubles; k++) out[k] = v[k];
}

inline BondCoeff unpack_coeff(const double *in)
{
  BondCoeff c;
  c.set = in[0] != 0.0;
  c.speeds = in[1] != 0.0;
  c.kn = in[2];
  c.ks = in[3];
  c.vp = in[4];
  c.vs = in[5];
  c.damp = in[6];
  c.strength.tension = in[7];
  c.strength.cohesion = in[8];
  c.strength.friction = in[9];
  return c;
}

}    // namespace mortar

#endif
