// The `scale` keyword of the particle-damping fixes (fix viscous/sphere,
// fix damping/cundall), parsed the same way for both engines:
// `scale type ratio` (repeatable) or `scale v_name` (an atom-style
// variable), one style only. Engines evaluate the variable themselves.
// Engine-independent: plain C++.
#ifndef MORTAR_DAMPING_SCALE_SPEC_H
#define MORTAR_DAMPING_SCALE_SPEC_H

#include "mortar_coeff.h"    // InputError

#include <cstdlib>
#include <string>
#include <vector>

namespace mortar {

struct DampingScaleSpec {
  enum class Style { none, type, variable } style = Style::none;
  std::vector<double> by_type;    // 1..ntypes, with Style::type
  std::string variable;           // with Style::variable (without "v_")
};

// `args`: the words after the fix's coefficients; `where` names the fix in
// the messages. Throws InputError.
inline DampingScaleSpec parse_damping_scale(const std::vector<std::string> &args, int ntypes,
                                            const std::string &where)
{
  DampingScaleSpec spec;
  for (size_t a = 0; a < args.size();) {
    if (args[a] != "scale")
      throw InputError(where + ": unknown keyword '" + args[a] + "' (expected scale)");
    if (a + 1 >= args.size()) throw InputError(where + ": scale needs 'type ratio' or 'v_name'");
    const std::string &first = args[a + 1];
    if (first.compare(0, 2, "v_") == 0) {
      if (spec.style != DampingScaleSpec::Style::none)
        throw InputError(where + ": use one style of scale, by type or by variable");
      spec.style = DampingScaleSpec::Style::variable;
      spec.variable = first.substr(2);
      a += 2;
      continue;
    }
    if (spec.style == DampingScaleSpec::Style::variable)
      throw InputError(where + ": use one style of scale, by type or by variable");
    if (a + 2 >= args.size()) throw InputError(where + ": scale needs 'type ratio'");
    char *end = nullptr;
    const long type = std::strtol(first.c_str(), &end, 10);
    if (end == first.c_str() || *end != '\0' || type < 1 || type > ntypes)
      throw InputError(where + ": scale atom type " + first + " is not in 1.." +
                       std::to_string(ntypes));
    const std::string &text = args[a + 2];
    const double ratio = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0' || !(ratio >= 0.0))
      throw InputError(where + ": scale ratio must be >= 0, got " + text);
    if (spec.by_type.empty()) spec.by_type.assign(ntypes + 1, 1.0);
    spec.by_type[type] = ratio;
    spec.style = DampingScaleSpec::Style::type;
    a += 3;
  }
  return spec;
}

}    // namespace mortar

#endif
