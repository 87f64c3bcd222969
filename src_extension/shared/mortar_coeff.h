// The coefficients of one mortar bond type, as `bond_coeff N keyword value
// ...` gives them (LAMMPS's bond_coeff mortar, LIGGGHTS's fix_modify ID
// bond_coeff): parsing and validation with the same messages in both
// engines, the per-bond spring and dashpot constants derived from them, and
// their text and binary forms for data and restart files.
// Engine-independent: plain C++, no engine types.
#ifndef MORTAR_COEFF_H
#define MORTAR_COEFF_H

#include "mortar_inelastic.h"
#include "mortar_law.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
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
  Laws laws;                    // beyond the seed's brittle springs (mortar_inelastic.h)
};

// The keywords bond_coeff accepts, for the messages.
constexpr const char *kCoeffKeywords =
    "kn ks vp vs tension cohesion friction damp gn knee kneeopen crush crushslope gs yield harden "
    "rupture "
    "bondslip s1 s2 s3 residual shape";
constexpr int kCoeffDoubles = 27;    // size of the binary form (pack_coeff)
// First value of the binary form: its layout (restart files of the styles
// before the inelastic laws start with 0 or 1 there).
// 4: with the bilinear softening (3: the crushing law, 2: the laws of
// issue 11; such files are refused with the message of unpack_coeff).
constexpr double kCoeffFormat = 4.0;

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

inline bool is_law_keyword(const std::string &key)
{
  for (const char *k : {"gn", "knee", "kneeopen", "crush", "crushslope", "gs", "yield", "harden", "rupture",
                         "bondslip", "s1", "s2", "s3", "residual", "shape"})
    if (key == k) return true;
  return false;
}

// The laws the keywords choose, checked against each other and against the
// strengths (which the laws use: Ft is the softening peak, c and mu the
// softening shear capacity).
inline Laws parse_laws(const std::string &where,
                       const std::vector<std::pair<std::string, double>> &values,
                       const Strength &strength)
{
  Laws laws;
  auto given = [&](const char *key) {
    for (const auto &kv : values)
      if (kv.first == key) return true;
    return false;
  };
  auto value = [&](const char *key, double fallback) {
    for (const auto &kv : values)
      if (kv.first == key) return kv.second;
    return fallback;
  };
  auto positive = [&](const char *key) {
    const double v = value(key, 0.0);
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError(where + ": " + key + " must be a finite number > 0, got " +
                       number_text(v));
    return v;
  };
  // a tangent slope over kn, default 0, in [0, 1) (1 would be no yield at all)
  auto hardening_slope = [&](const char *key, const char *what) {
    const double v = value(key, 0.0);
    if (!(v >= 0.0 && v < 1.0))
      throw InputError(where + ": " + key + " must be in [0, 1) (" + what + "), got " +
                       number_text(v));
    return v;
  };
  if (given("gn")) {
    if (!(strength.tension > 0.0) || !std::isfinite(strength.tension))
      throw InputError(where + ": gn (normal softening) needs a finite 'tension Ft' > 0: Ft is "
                               "the peak of the softening law");
    laws.normal = NormalLaw::softening;
    laws.gn = positive("gn");
  }
  if (given("knee")) {
    if (!given("gn"))
      throw InputError(where + ": knee (bilinear softening) shapes the normal softening: give "
                               "'tension Ft gn G' too");
    laws.knee = value("knee", 0.0);
    laws.knee_open = value("kneeopen", laws.knee_open);
    if (!(laws.knee > 0.0 && laws.knee < 1.0))
      throw InputError(where + ": knee (the force at the knee / Ft) must be in (0, 1), got " +
                       number_text(laws.knee));
    if (!(laws.knee_open > 0.0 && laws.knee_open < 1.0))
      throw InputError(where + ": kneeopen (where the knee lies along the falling branch) must "
                               "be in (0, 1), got " + number_text(laws.knee_open));
    if (!(laws.knee + laws.knee_open < 1.0))
      throw InputError(where + ": knee + kneeopen must be < 1 (the knee below the straight "
                               "line from the peak to the end: the branch steepens first), got " +
                       number_text(laws.knee) + " + " + number_text(laws.knee_open) +
                       "; knee + kneeopen = 1 is the linear law: leave knee out");
  } else if (given("kneeopen")) {
    throw InputError(where + ": kneeopen belongs to the bilinear softening: give 'knee R' too");
  }
  if (given("crush")) {
    if (!given("gn"))
      throw InputError(where + ": crush (compressive crushing) extends the normal softening: "
                               "give 'tension Ft gn G' too");
    laws.normal = NormalLaw::crushing;
    laws.crush = positive("crush");
    laws.crush_slope = hardening_slope("crushslope", "the hardening slope of the crushing over kn");
  } else if (given("crushslope")) {
    throw InputError(where + ": crushslope belongs to the crushing law: give 'crush Fc' too");
  }
  if (given("yield")) {
    if (given("gn"))
      throw InputError(where + ": yield (steel) and gn (normal softening) are two normal laws; "
                               "give one");
    if (std::isfinite(strength.tension))
      throw InputError(where + ": yield (steel) ruptures at the strain 'rupture e', not at a "
                               "force: leave tension out (inf)");
    laws.normal = NormalLaw::steel;
    laws.fy = positive("yield");
    laws.harden = hardening_slope("harden", "the hardening slope over kn");
    laws.rupture = value("rupture", kInfinity);
    if (!(laws.rupture > 0.0))
      throw InputError(where + ": rupture must be a strain > 0 or inf, got " +
                       number_text(laws.rupture));
  } else if (given("harden") || given("rupture")) {
    throw InputError(where + ": harden and rupture belong to the steel law: give 'yield Fy' too");
  }
  if (given("gs")) {
    if (!(strength.cohesion > 0.0) || !std::isfinite(strength.cohesion))
      throw InputError(where + ": gs (shear softening) needs a finite 'cohesion c' > 0: c is "
                               "the peak of the softening law");
    laws.shear = ShearLaw::softening;
    laws.gs = positive("gs");
  }
  const bool slip_part = given("s1") || given("s2") || given("s3") || given("residual") ||
                         given("shape");
  if (given("bondslip")) {
    if (given("gs") || std::isfinite(strength.cohesion))
      throw InputError(where + ": bondslip is a shear law of its own: leave cohesion (inf) and "
                               "gs out");
    BondSlip &p = laws.slip;
    p.fmax = positive("bondslip");
    for (const char *key : {"s1", "s2", "s3"})
      if (!given(key))
        throw InputError(where + ": bondslip needs the slips s1, s2 and s3 (end of the rising "
                                 "branch, of the plateau, of the decay)");
    p.s1 = positive("s1");
    p.s2 = value("s2", 0.0);
    p.s3 = value("s3", 0.0);
    if (!(p.s2 >= p.s1) || !(p.s3 > p.s2) || !std::isfinite(p.s3))
      throw InputError(where + ": bondslip needs 0 < s1 <= s2 < s3 (finite), got s1 " +
                       number_text(p.s1) + " s2 " + number_text(p.s2) + " s3 " +
                       number_text(p.s3));
    p.fres = value("residual", 0.4 * p.fmax);
    if (!(p.fres >= 0.0 && p.fres <= p.fmax))
      throw InputError(where + ": residual must be in [0, Fmax], got " + number_text(p.fres));
    p.alpha = value("shape", 0.4);
    if (!(p.alpha > 0.0 && p.alpha <= 1.0))
      throw InputError(where + ": shape (the exponent of the rising branch) must be in (0, 1], "
                               "got " + number_text(p.alpha));
    laws.shear = ShearLaw::bond_slip;
  } else if (slip_part) {
    throw InputError(where + ": s1, s2, s3, residual and shape belong to the bond-slip law: give "
                             "'bondslip Fmax' too");
  }
  return laws;
}

}    // namespace detail

// What is wrong with the laws of a type for one bond of springs k, or ""
// (the works of separation must be large enough that the softening branch
// does not snap back: G >= Ft^2/(2 kn), G > c^2/(2 ks)).
inline std::string law_problem(const BondCoeff &c, const Springs &k)
{
  const Laws &laws = c.laws;
  if ((laws.normal == NormalLaw::softening || laws.normal == NormalLaw::crushing) &&
      laws.gn < smallest_work_of_separation(k.kn, c.strength.tension))
    return "gn " + number_text(laws.gn) + " is below Ft^2/(2 kn) = " +
           number_text(smallest_work_of_separation(k.kn, c.strength.tension)) +
           ", the elastic energy at the peak: the softening branch would snap back (kn " +
           number_text(k.kn) + ", Ft " + number_text(c.strength.tension) + ")";
  if (laws.shear == ShearLaw::softening &&
      !(laws.gs > smallest_work_of_separation(k.ks, c.strength.cohesion)))
    return "gs " + number_text(laws.gs) + " must exceed c^2/(2 ks) = " +
           number_text(smallest_work_of_separation(k.ks, c.strength.cohesion)) +
           ", the elastic energy at the peak: the softening branch would snap back (ks " +
           number_text(k.ks) + ", c " + number_text(c.strength.cohesion) + ")";
  return "";
}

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
  std::vector<std::pair<std::string, double>> law_values;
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
    } else if (detail::is_law_keyword(key)) {
      law_values.emplace_back(key, v);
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
  c.laws = detail::parse_laws(where, law_values, c.strength);
  if (!speeds) {
    const std::string problem = law_problem(c, Springs{kn, ks, 0.0, 0.0});
    if (!problem.empty()) throw InputError(where + ": " + problem);
  }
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
  const Laws &laws = c.laws;
  if (laws.normal == NormalLaw::softening || laws.normal == NormalLaw::crushing)
    s += " gn " + number_text(laws.gn);
  if (laws.knee > 0.0)
    s += " knee " + number_text(laws.knee) + " kneeopen " + number_text(laws.knee_open);
  if (laws.normal == NormalLaw::crushing)
    s += " crush " + number_text(laws.crush) + " crushslope " + number_text(laws.crush_slope);
  if (laws.normal == NormalLaw::steel)
    s += " yield " + number_text(laws.fy) + " harden " + number_text(laws.harden) + " rupture " +
         number_text(laws.rupture);
  if (laws.shear == ShearLaw::softening) s += " gs " + number_text(laws.gs);
  if (laws.shear == ShearLaw::bond_slip)
    s += " bondslip " + number_text(laws.slip.fmax) + " s1 " + number_text(laws.slip.s1) +
         " s2 " + number_text(laws.slip.s2) + " s3 " + number_text(laws.slip.s3) +
         " residual " + number_text(laws.slip.fres) + " shape " + number_text(laws.slip.alpha);
  return s;
}

// Binary form for restart files: kCoeffDoubles values, the first the
// layout (kCoeffFormat, negative when the type is not set).
inline void pack_coeff(const BondCoeff &c, double *out)
{
  const Laws &l = c.laws;
  const double v[kCoeffDoubles] = {c.set ? kCoeffFormat : -kCoeffFormat,
                                   c.speeds ? 1.0 : 0.0, c.kn, c.ks, c.vp, c.vs, c.damp,
                                   c.strength.tension, c.strength.cohesion, c.strength.friction,
                                   static_cast<double>(l.normal), static_cast<double>(l.shear),
                                   l.gn, l.fy, l.harden, l.rupture, l.gs, l.slip.fmax, l.slip.s1,
                                   l.slip.s2, l.slip.s3, l.slip.fres, l.slip.alpha, l.crush,
                                   l.crush_slope, l.knee, l.knee_open};
  for (int k = 0; k < kCoeffDoubles; k++) out[k] = v[k];
}

// Throws InputError for a binary form of another layout.
inline BondCoeff unpack_coeff(const double *in)
{
  if (std::fabs(in[0]) != kCoeffFormat)
    throw InputError("the bond coefficients in the restart file were written by another version "
                     "of the mortar styles (layout " + number_text(in[0]) + ", expected " +
                     number_text(kCoeffFormat) + "); give them again with bond_coeff, or "
                     "continue from a data file");
  BondCoeff c;
  c.set = in[0] > 0.0;
  c.speeds = in[1] != 0.0;
  c.kn = in[2];
  c.ks = in[3];
  c.vp = in[4];
  c.vs = in[5];
  c.damp = in[6];
  c.strength.tension = in[7];
  c.strength.cohesion = in[8];
  c.strength.friction = in[9];
  Laws &l = c.laws;
  l.normal = static_cast<NormalLaw>(static_cast<int>(in[10]));
  l.shear = static_cast<ShearLaw>(static_cast<int>(in[11]));
  l.gn = in[12];
  l.fy = in[13];
  l.harden = in[14];
  l.rupture = in[15];
  l.gs = in[16];
  l.slip.fmax = in[17];
  l.slip.s1 = in[18];
  l.slip.s2 = in[19];
  l.slip.s3 = in[20];
  l.slip.fres = in[21];
  l.slip.alpha = in[22];
  l.crush = in[23];
  l.crush_slope = in[24];
  l.knee = in[25];
  l.knee_open = in[26];
  return c;
}

}    // namespace mortar

#endif
