/* fix mortar for LIGGGHTS: see fix_mortar_liggghts.h and docs/liggghts.md. */

#include "fix_mortar_liggghts.h"
#include "fix_mortar_history_liggghts.h"
#include "mortar_force_loop.h"
#include "mortar_timestep.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "output.h"
#include "update.h"

#include <mpi.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdlib>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace mortar_liggghts {

static const int BREAK_COLUMNS = mortar::kBreakColumns;

static std::string format(const char *fmt, ...)
{
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof(buf), fmt, ap);
  va_end(ap);
  return std::string(buf);
}

/* ---------------------------------------------------------------------- */

FixMortar::FixMortar(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), nbondtypes(1), h(NULL),
    reach_(0.0), fbuf(NULL), maxfbuf(0), coordination(NULL), maxcoord(0), commflag(COMM_FORCE),
    energy_(0.0), energy_step(-1), dtcheck(mortar::DtCheck::warn), breaks_every(0),
    bonds_every(0), check_every(100),
    dtcrit_step(-1), dtcrit_value(0.0)
{
  if (igroup != 0)
    fail_all(format("fix %s mortar: the group must be 'all' (the fix holds every mortar bond), "
                    "got '%s'", id, arg[1]));
  for (int i = 0; i < modify->nfix; i++)
    if (modify->fix[i] && strcmp(modify->fix[i]->style, "mortar") == 0 &&
        strcmp(modify->fix[i]->id, id) != 0)
      fail_all(format("fix %s mortar: fix mortar is already defined (ID %s); define it once", id,
                      modify->fix[i]->id));
  if (domain->dimension != 2)
    fail_all(format("fix %s mortar is 2D only (dimension 2); this input is 3D", id));
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    fail_all(format("fix %s mortar requires per-atom radius, mass, omega and torque: use "
                    "'atom_style sphere' (or granular)", id));
  if (atom->map_style == 0)
    fail_all(format("fix %s mortar requires an atom map to find bond partners: add "
                    "'atom_modify map array' before the box is created", id));

  mortar::FixOptions options;
  try {
    options = mortar::parse_fix_options(
        std::vector<std::string>(arg + 3, arg + narg), format("fix %s mortar", id), {"bondtypes"},
        format("; bond coefficients and bond creation go in 'fix_modify %s bond_coeff ...' and "
               "'fix_modify %s create_bonds ...'", id, id));
  } catch (mortar::InputError &e) {
    fail_all(e.what());
  }
  nbondtypes = options.bondtypes;
  dtcheck = options.dtcheck;
  breaks_every = options.breaks_every;
  bonds_every = options.bonds_every;
  check_every = options.check_every;
  coeff.assign(nbondtypes + 1, Coeff());

  restart_global = 1;
  scalar_flag = 1;
  extscalar = 1;
  vector_flag = 1;
  size_vector = 8;    // f_m[6], bonds turned off, is 0: LIGGGHTS has no delete_bonds
  global_freq = 1;
  extvector = 0;
  virial_flag = 1;
  nevery = 1;
  comm_forward = 1;
  comm_reverse = 3;
  if (breaks_every > 0) {
    local_flag = 1;
    size_local_cols = BREAK_COLUMNS;
    size_local_rows = 0;
    local_freq = breaks_every;
  }


  breaks.keep_rows(breaks_every > 0);
  if (!options.log.empty()) {
    const std::string problem = breaks.log_to(options.log, options.append, comm->me == 0);
    if (!problem.empty())
      fail_one(format("fix %s mortar: cannot open breakage log '%s': %s", id,
                      options.log.c_str(), problem.c_str()));
  }
}

FixMortar::~FixMortar()
{
  memory->destroy(fbuf);
  memory->destroy(coordination);

}

int FixMortar::setmask()
{
  return POST_FORCE | END_OF_STEP | MIN_POST_FORCE | THERMO_ENERGY | POST_RUN;
}

void FixMortar::post_create()
{
  h = FixMortarHistory::instance(lmp);
  if (bonds_every <= 0) return;
  const std::string fid = std::string(id) + "_bonds";
  if (modify->find_fix(fid.c_str()) >= 0) return;
  const std::string every = format("%d", bonds_every);
  char *args[5];
  args[0] = const_cast<char *>(fid.c_str());
  args[1] = const_cast<char *>("all");
  args[2] = const_cast<char *>("MORTAR_BONDS");
  args[3] = const_cast<char *>(every.c_str());
  args[4] = id;
  modify->add_fix(5, args);
}

/* ---- messages ---------------------------------------------------------- */

void FixMortar::message(const std::string &text) const
{
  if (comm->me != 0) return;
  if (screen) fprintf(screen, "%s\n", text.c_str());
  if (logfile) fprintf(logfile, "%s\n", text.c_str());
}

void FixMortar::fail_all(const std::string &text)
{
  error->all(FLERR, text.c_str());
  std::abort();    // not reached: Error::all ends the run
}

void FixMortar::fail_one(const std::string &text)
{
  error->one(FLERR, text.c_str());
  std::abort();
}

/* ---- fix_modify: bond_coeff, create_bonds ------------------------------ */

int FixMortar::modify_param(int narg, char **arg)
{
  if (strcmp(arg[0], "bond_coeff") == 0) {
    parse_bond_coeff(narg - 1, &arg[1]);
    return narg;
  }
  if (strcmp(arg[0], "create_bonds") == 0) {
    add_create_request(narg - 1, &arg[1]);
    return 7;
  }
  fail_all(format("fix_modify %s: unknown keyword '%s' (fix mortar accepts 'bond_coeff N "
                  "keyword value ...', 'create_bonds many G1 G2 type rmin rmax' and 'energy "
                  "yes/no')", id, arg[0]));
  return 0;
}

static bool parse_number(const char *text, double &out)
{
  char *end = NULL;
  errno = 0;
  out = strtod(text, &end);
  return end != text && *end == '\0';
}

/* bond_coeff N keyword value ...  (the keywords of LAMMPS's bond_coeff
   mortar, parsed and validated by mortar_coeff.h) */

void FixMortar::parse_bond_coeff(int narg, char **arg)
{
  const std::string where = format("fix_modify %s bond_coeff", id);
  if (narg < 1) fail_all(where + ": expected 'N keyword value ...'");
  // N, *, M*, *N or M*N, as bond_coeff takes it
  int ilo = -1, ihi = -1;
  {
    const std::string t = arg[0];
    const size_t star = t.find('*');
    char *end = NULL;
    if (star == std::string::npos) {
      ilo = ihi = static_cast<int>(strtol(t.c_str(), &end, 10));
      if (t.empty() || *end != '\0') ilo = ihi = -1;
    } else {
      const std::string lo = t.substr(0, star), hi = t.substr(star + 1);
      ilo = lo.empty() ? 1 : static_cast<int>(strtol(lo.c_str(), &end, 10));
      if (!lo.empty() && *end != '\0') ilo = -1;
      ihi = hi.empty() ? nbondtypes : static_cast<int>(strtol(hi.c_str(), &end, 10));
      if (!hi.empty() && *end != '\0') ihi = -1;
    }
  }
  if (ilo < 1 || ihi > nbondtypes || ilo > ihi)
    fail_all(format("fix_modify %s bond_coeff: bond type '%s' is not in 1..%d (set the number "
                    "of types with the fix's bondtypes keyword)", id, arg[0], nbondtypes));
  Coeff c;
  try {
    c = mortar::parse_bond_coeff(std::vector<std::string>(arg + 1, arg + narg), where);
  } catch (mortar::InputError &e) {
    fail_all(e.what());
  }
  for (int t = ilo; t <= ihi; t++) coeff[t] = c;
}

/* create_bonds many G1 G2 type rmin rmax (as LAMMPS's create_bonds many),
   carried out at the next setup, when the ghost atoms are in place. */

void FixMortar::add_create_request(int narg, char **arg)
{
  if (narg < 6 || strcmp(arg[0], "many") != 0)
    fail_all(format("fix_modify %s create_bonds: expected 'create_bonds many G1 G2 type rmin "
                    "rmax'", id));
  const int g1 = group->find(arg[1]), g2 = group->find(arg[2]);
  if (g1 < 0) fail_all(format("fix_modify %s create_bonds: no group '%s'", id, arg[1]));
  if (g2 < 0) fail_all(format("fix_modify %s create_bonds: no group '%s'", id, arg[2]));
  char *end = NULL;
  const long type = strtol(arg[3], &end, 10);
  if (*end != '\0' || type < 1 || type > nbondtypes)
    fail_all(format("fix_modify %s create_bonds: bond type must be in 1..%d, got '%s'", id,
                    nbondtypes, arg[3]));
  double rmin, rmax;
  if (!parse_number(arg[4], rmin) || !parse_number(arg[5], rmax) || !(rmin >= 0.0) ||
      !(rmax > rmin) || !std::isfinite(rmax))
    fail_all(format("fix_modify %s create_bonds: need 0 <= rmin < rmax (finite), got %s %s", id,
                    arg[4], arg[5]));
  CreateRequest r;
  r.group1bit = group->bitmask[g1];
  r.group2bit = group->bitmask[g2];
  r.type = static_cast<int>(type);
  r.rmin = rmin;
  r.rmax = rmax;
  r.group1 = arg[1];
  r.group2 = arg[2];
  requests.push_back(r);
}

/* ---------------------------------------------------------------------- */

void FixMortar::init()
{
  h = FixMortarHistory::instance(lmp);
  if (!comm->ghost_velocity)
    fail_all(format("fix %s mortar requires ghost velocities: use 'communicate single vel yes'",
                    id));
  std::string missing;
  for (int t = 1; t <= nbondtypes; t++)
    if (!coeff[t].set) missing += format(" %d", t);
  if (!missing.empty())
    fail_all(format("fix %s mortar: no coefficients for bond type(s)%s: add 'fix_modify %s "
                    "bond_coeff N kn K ks K ...' (or vp V vs V) for every type", id,
                    missing.c_str(), id));
  int count = 0;
  for (int i = 0; i < modify->nfix; i++)
    if (strcmp(modify->fix[i]->style, "mortar") == 0) count++;
  if (count > 1) fail_all(format("fix %s mortar: fix mortar is defined %d times", id, count));

  // longest bond the ghost shell must cover: 1.5 x the longest bond length
  // (existing or requested), the margin LAMMPS gives bonds too
  double lmax = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < h->bonds_of(i); m++) lmax = std::max(lmax, h->slot(i, m)[R0]);
  for (size_t r = 0; r < requests.size(); r++) lmax = std::max(lmax, requests[r].rmax);
  double all = 0.0;
  MPI_Allreduce(&lmax, &all, 1, MPI_DOUBLE, MPI_MAX, world);
  reach_ = 1.5 * all;
}

/* LIGGGHTS's granular ghost optimisation sends an atom across a sub-domain
   face when it is within cutghost/2 + skin/2 + its radius of it, so
   2 x reach guarantees every partner within `reach` of a local atom. */

double FixMortar::extend_cut_ghost()
{
  return 2.0 * reach_;
}

/* ---------------------------------------------------------------------- */

void FixMortar::setup(int vflag)
{
  h->write_back();
  adopt_data_file_bonds();
  if (!requests.empty()) {
    create_bonds();
    requests.clear();
  }
  refresh_springs();
  h->store.valid = false;    // new bonds, new constants
  compute_bonds(true, vflag);
  process_breaks();
  if (breaks_every > 0 && update->ntimestep % breaks_every == 0) refresh_local_array();
  check_timestep();
}

void FixMortar::min_setup(int vflag)
{
  setup(vflag);
}

void FixMortar::post_force(int vflag)
{
  compute_bonds(false, vflag);
  drop_separated_histories();
}

/* LIGGGHTS keeps the tangential history of a contact whose discs no longer
   overlap until the next neighbour-list build (pair_gran_base.h zeroes it
   only in surfacesClose(), which it never calls for spheres with the
   default contact distance), so a pair that parts and touches again within
   one neighbour interval resumes its old tangential spring; LAMMPS zeroes
   it at once. A mortar bond's pieces part and touch again all the time once
   it has broken, so the fix zeroes the history of every pair that does not
   overlap after the pair style has run, as LAMMPS's granular styles do. */

void FixMortar::drop_separated_histories()
{
  Pair *pair = force->pair;
  if (!pair || !pair->list || !pair->listgranhistory) return;
  NeighList *list = pair->list, *history = pair->listgranhistory;
  const int dnum = history->dnum;
  if (dnum <= 0 || !history->firstdouble) return;
  double **x = atom->x;
  double *radius = atom->radius;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    double *values = history->firstdouble[i];
    int *touching = history->firstneigh ? history->firstneigh[i] : NULL;
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double radsum = radius[i] + radius[j];
      if (dx * dx + dy * dy + dz * dz < radsum * radsum) continue;
      std::fill(values + dnum * jj, values + dnum * (jj + 1), 0.0);
      if (touching) touching[jj] = 0;
    }
  }
}

void FixMortar::min_post_force(int vflag)
{
  compute_bonds(false, vflag);
  process_breaks();
}

/* Breaks are reduced over the ranks only when someone looks (as in the
   LAMMPS fix): at output steps, local-array refreshes, the end of the run,
   and whenever the global vector is read; each rank keeps its records
   until then, so nothing is lost and the other steps need no global
   synchronisation. */

void FixMortar::end_of_step()
{
  const bigint step = update->ntimestep;
  if (check_every > 0 && step % check_every == 0) check_finite();
  const bool refresh = breaks_every > 0 && step % breaks_every == 0;
  if (refresh || step == output->next || step == update->laststep) process_breaks();
  if (refresh) refresh_local_array();
}

void FixMortar::post_run()
{
  h->write_back();
  process_breaks();
}

/* ---- bond creation ----------------------------------------------------- */

/* Bonds read by read_data (atom_style hybrid sphere molecular: the same
   data files as LAMMPS's hybrid sphere bond) become mortar bonds at the
   next setup, of the same type, with the reference length they have then
   (as LAMMPS's bond_style mortar takes them), and leave LIGGGHTS's own bond
   lists, which no bond style would compute. With newton off (required by
   LIGGGHTS's granular pair styles) every bond is listed with both atoms;
   the atom of the smaller ID keeps it. */

void FixMortar::adopt_data_file_bonds()
{
  if (!atom->molecular || atom->nbonds == 0) return;
  if (force->newton_bond)
    fail_all(format("fix %s mortar: the data file's bonds become mortar bonds only with "
                    "newton_bond off ('newton off', as LIGGGHTS's granular pair styles need)",
                    id));
  double **x = atom->x;
  int *tag = atom->tag;
  int need = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    int mine = h->bonds_of(i);
    for (int m = 0; m < atom->num_bond[i]; m++)
      if (tag[i] < atom->bond_atom[i][m]) mine++;
    need = std::max(need, mine);
  }
  int need_all = 0;
  MPI_Allreduce(&need, &need_all, 1, MPI_INT, MPI_MAX, world);
  h->grow_slots(need_all);
  bigint adopted = 0, adopted_all = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    for (int m = 0; m < atom->num_bond[i]; m++) {
      const int partner = atom->bond_atom[i][m], type = atom->bond_type[i][m];
      if (tag[i] > partner || type <= 0) continue;
      if (type > nbondtypes)
        fail_one(format("fix %s mortar: bond %d-%d of the data file has type %d; the fix has "
                        "%d bond types (keyword bondtypes)", id, tag[i], partner, type,
                        nbondtypes));
      int j = atom->map(partner);
      if (j < 0)
        fail_one(format("fix %s mortar: the partner %d of the data-file bond of atom %d is not "
                        "within the ghost cutoff; raise it with 'communicate single cutoff'",
                        id, partner, tag[i]));
      j = domain->closest_image(i, j);
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
      double *b = h->add_slot(i);
      b[PARTNER] = static_cast<double>(partner);
      b[TYPE] = static_cast<double>(type);
      b[R0] = sqrt(dx * dx + dy * dy);
      b[US] = 0.0;    // constants: refresh_springs
      adopted++;
    }
    atom->num_bond[i] = 0;
  }
  MPI_Allreduce(&adopted, &adopted_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  atom->nbonds = 0;
  message(format("fix %s mortar: %lld bonds of the data file are mortar bonds now", id,
                 static_cast<long long>(adopted_all)));
}

void FixMortar::create_bonds()
{
  const int nlocal = atom->nlocal, nall = atom->nlocal + atom->nghost;
  double **x = atom->x;
  double *radius = atom->radius;
  int *tag = atom->tag;
  int *mask = atom->mask;

  for (size_t ir = 0; ir < requests.size(); ir++) {
    const CreateRequest &req = requests[ir];
    const double rminsq = req.rmin * req.rmin, rmaxsq = req.rmax * req.rmax;

    // 2D cells of size rmax over local + ghost atoms
    double lo[2] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    double hi[2] = {-lo[0], -lo[1]};
    for (int i = 0; i < nall; i++)
      for (int d = 0; d < 2; d++) {
        lo[d] = std::min(lo[d], x[i][d]);
        hi[d] = std::max(hi[d], x[i][d]);
      }
    double cell = req.rmax;
    int nb[2] = {1, 1};
    if (nall > 0) {
      for (;;) {
        for (int d = 0; d < 2; d++)
          nb[d] = std::max(1, static_cast<int>((hi[d] - lo[d]) / cell) + 1);
        if (static_cast<double>(nb[0]) * nb[1] <= 4.0 * nall + 1024.0) break;
        cell *= 2.0;
      }
    }
    std::vector<int> head(static_cast<size_t>(nb[0]) * nb[1], -1), next(nall, -1);
    std::vector<int> cx(nall), cy(nall);
    for (int i = nall - 1; i >= 0; i--) {
      cx[i] = std::min(nb[0] - 1, static_cast<int>((x[i][0] - lo[0]) / cell));
      cy[i] = std::min(nb[1] - 1, static_cast<int>((x[i][1] - lo[1]) / cell));
      const size_t c = static_cast<size_t>(cy[i]) * nb[0] + cx[i];
      next[i] = head[c];
      head[c] = i;
    }

    std::vector<std::vector<int> > found(nlocal);
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & (req.group1bit | req.group2bit))) continue;
      for (int ky = std::max(0, cy[i] - 1); ky <= std::min(nb[1] - 1, cy[i] + 1); ky++)
        for (int kx = std::max(0, cx[i] - 1); kx <= std::min(nb[0] - 1, cx[i] + 1); kx++)
          for (int j = head[static_cast<size_t>(ky) * nb[0] + kx]; j >= 0; j = next[j]) {
            if (tag[i] >= tag[j]) continue;    // the smaller ID holds the bond
            // distance as LAMMPS's create_bonds computes it (same on every rank)
            const double delx = x[i][0] - x[j][0], dely = x[i][1] - x[j][1];
            const double rsq = delx * delx + dely * dely;
            if (rsq < rminsq || rsq > rmaxsq) continue;
            const bool match = ((mask[i] & req.group1bit) && (mask[j] & req.group2bit)) ||
                               ((mask[i] & req.group2bit) && (mask[j] & req.group1bit));
            if (!match) continue;
            bool dup = false;
            for (int m = 0; m < h->bonds_of(i) && !dup; m++)
              if (static_cast<int>(h->slot(i, m)[PARTNER]) == tag[j]) dup = true;
            for (size_t k = 0; k < found[i].size() && !dup; k++)
              if (found[i][k] == tag[j]) dup = true;
            if (!dup) found[i].push_back(tag[j]);
          }
    }

    int need = 0;
    bigint mine = 0, total = 0;
    for (int i = 0; i < nlocal; i++) {
      need = std::max(need, h->bonds_of(i) + static_cast<int>(found[i].size()));
      mine += static_cast<bigint>(found[i].size());
    }
    int need_all = 0;
    MPI_Allreduce(&need, &need_all, 1, MPI_INT, MPI_MAX, world);
    h->grow_slots(need_all);
    x = atom->x;

    for (int i = 0; i < nlocal; i++) {
      // partners in ID order, so that the bond order does not depend on the ranks
      std::sort(found[i].begin(), found[i].end());
      for (size_t k = 0; k < found[i].size(); k++) {
        int j = atom->map(found[i][k]);
        j = domain->closest_image(i, j);
        const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
        const double r0 = sqrt(dx * dx + dy * dy);
        if (!(r0 > 1e-12 * (radius[i] + radius[j])))
          fail_one(format("fix %s mortar: atoms %d and %d coincide (r0 = %g); a bond needs "
                          "distinct centres", id, tag[i], tag[j], r0));
        double *b = h->add_slot(i);
        b[PARTNER] = static_cast<double>(found[i][k]);
        b[TYPE] = static_cast<double>(req.type);
        b[R0] = r0;
        b[US] = 0.0;
        const mortar::Springs ks = springs_of(req.type, atom->rmass[i], atom->rmass[j], r0);
        b[KN] = ks.kn;
        b[KS] = ks.ks;
        b[CN] = ks.cn;
        b[CS] = ks.cs;
      }
    }
    MPI_Allreduce(&mine, &total, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    message(format("fix %s mortar: created %lld bonds of type %d between groups %s and %s, "
                   "%g <= r <= %g", id, static_cast<long long>(total), req.type,
                   req.group1.c_str(), req.group2.c_str(), req.rmin, req.rmax));
  }
}

/* ---- forces ------------------------------------------------------------ */

/* The per-bond constants, cached in the slots (the same springs_of() as the
   LAMMPS adapter's per-bond cache, so the values are identical). */

void FixMortar::refresh_springs()
{
  double *rmass = atom->rmass;
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < h->bonds_of(i); m++) {
      double *b = h->slot(i, m);
      const int j = atom->map(static_cast<int>(b[PARTNER]));
      if (j < 0)
        fail_one(format("fix %s mortar: bond partner %d of atom %d is missing at setup (step "
                        "%lld): the bond is longer than the ghost cutoff covers (%g)", id,
                        static_cast<int>(b[PARTNER]), atom->tag[i],
                        static_cast<long long>(update->ntimestep), reach_));
      const int type = static_cast<int>(b[TYPE]);
      const mortar::Springs k = springs_of(type, rmass[i], rmass[j], b[R0]);
      const std::string problem =
          coeff[type].speeds ? mortar::law_problem(coeff[type], k) : std::string();
      if (!problem.empty())
        fail_one(format("fix %s mortar bond_coeff %d: bond %d-%d (r0 = %g, springs from vp %g "
                        "vs %g): %s", id, type, atom->tag[i], static_cast<int>(b[PARTNER]), b[R0],
                        coeff[type].vp, coeff[type].vs, problem.c_str()));
      b[KN] = k.kn;
      b[KS] = k.ks;
      b[CN] = k.cn;
      b[CS] = k.cs;
    }
}

mortar::Springs FixMortar::springs_of(int type, double mi, double mj, double r0) const
{
  return mortar::springs_for(coeff[type], mi, mj, r0);
}

void FixMortar::compute_bonds(bool setup_call, int vflag)
{
  if (vflag) v_setup(vflag);
  else evflag = 0;

  const int nall = atom->nlocal + atom->nghost;
  if (atom->nmax > maxfbuf) {
    maxfbuf = atom->nmax;
    memory->destroy(fbuf);
    // rows 0..maxfbuf-1: forces, rows maxfbuf..: torques (the force loop
    // writes them through separate pointers)
    memory->create(fbuf, 2 * maxfbuf, 3, "mortar:fbuf");
  }
  if (nall > 0) {
    memset(&fbuf[0][0], 0, sizeof(double) * 3 * nall);
    memset(&fbuf[maxfbuf][0], 0, sizeof(double) * 3 * nall);
  }

  // setup recomputes forces at a step already taken: no new displacement
  const double dt = (setup_call || update->setupflag) ? 0.0 : update->dt;
  bool damped = false;
  for (int t = 1; t <= nbondtypes; t++)
    if (coeff[t].damp > 0.0) damped = true;
  energy_ = 0.0;
  if (damped) eval_bonds<true>(dt, vflag);
  else eval_bonds<false>(dt, vflag);

  commflag = COMM_FORCE;
  comm->reverse_comm_fix(this);

  double **f = atom->f, **torque = atom->torque;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    f[i][0] += fbuf[i][0];
    f[i][1] += fbuf[i][1];
    torque[i][2] += fbuf[maxfbuf + i][2];
  }
  energy_step = update->ntimestep;
}

/* The bond-ordered store: the bonds of the slots as rows (owner, partner
   image, type) with their history and constants in contiguous arrays, the
   layout of LAMMPS's bond list, so that both engines run the same chunked
   force loop (mortar_force_loop.h). Built after each neighbour build (the
   partners' ghost indices change only there), written back to the slots
   before atoms move between ranks or in memory, and at the end of a run. */

void FixMortar::build_store()
{
  h->write_back();
  double *radius = atom->radius;
  int *tag = atom->tag;
  h->store.clear();
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < h->bonds_of(i); m++) {
      const double *b = h->slot(i, m);
      const int partner = static_cast<int>(b[PARTNER]);
      const int type = static_cast<int>(b[TYPE]);
      int j = atom->map(partner);
      if (j < 0)
        fail_one(format("fix %s mortar: bond partner %d of atom %d is missing at step %lld: "
                        "the bond is longer than the ghost cutoff covers (1.5 x the longest "
                        "bond at setup = %g); give the bond a finite tension or a larger "
                        "'communicate single cutoff'", id, partner, tag[i],
                        static_cast<long long>(update->ntimestep), reach_));
      j = domain->closest_image(i, j);
      const mortar::Strength &st = coeff[type].strength;
      h->store.add(i, j, type, m, b, mortar::contact_fraction(radius[i], radius[j]), st);
    }
  // chunks with a bond of an inelastic type take the laws' scalar path
  const int nbond = h->store.size();
  const int nchunks = (nbond + mortar::kChunkSize - 1) / mortar::kChunkSize;
  h->store.chunk_inelastic.assign(nchunks, 0);
  h->store.chunk_type.assign(nchunks, 0);
  for (int chunk = 0; chunk < nchunks; chunk++) {
    const int start = chunk * mortar::kChunkSize;
    const int end = std::min(nbond, start + mortar::kChunkSize);
    int common = h->store.rows[3 * start + 2];
    for (int k = start; k < end; k++) {
      const int type = h->store.rows[3 * k + 2];
      if (type != common) common = 0;
      if (coeff[type].laws.inelastic()) h->store.chunk_inelastic[chunk] = 1;
    }
    h->store.chunk_type[chunk] = common;
  }
  h->store.ncalls = neighbor->ncalls;
  h->store.valid = true;
  h->store.advanced = false;
}

template <bool DAMPED> void FixMortar::eval_bonds(double dt, int vflag)
{
  if (!h->store.valid || h->store.ncalls != neighbor->ncalls) build_store();
  double **x = atom->x;
  int *tag = atom->tag;
  const bool tally = vflag && vflag_global;
  const int nbond = h->store.size();
  static const double no_types[1] = {0.0};
  static const mortar::Strength no_strength[1] = {mortar::Strength()};

  mortar::LawInput in = mortar::LawInput();
  in.x = nbond ? atom->x[0] : nullptr;
  in.v = nbond ? atom->v[0] : nullptr;
  in.omega = nbond ? atom->omega[0] : nullptr;
  in.kn_type = in.ks_type = no_types;    // every bond reads its own constants
  in.strength_type = no_strength;
  in.dt = dt;
  // the inelastic pass reads strengths and laws by type
  std::vector<mortar::Strength> strength_type(nbondtypes + 1);
  std::vector<mortar::Laws> laws_type(nbondtypes + 1);
  const std::vector<double> zero_type(nbondtypes + 1, 0.0);    // springs are per bond here
  for (int t = 1; t <= nbondtypes; t++) {
    strength_type[t] = coeff[t].strength;
    laws_type[t] = coeff[t].laws;
  }
  mortar::LawChunk out;
  bool broke = false;
  for (int start = 0; start < nbond; start += mortar::kChunkSize) {
    const int count = std::min(mortar::kChunkSize, nbond - start);
    int *rows = &h->store.rows[3 * start];
    in.rows = rows;
    in.us = &h->store.us[start];
    in.r0 = &h->store.r0[start];
    in.fraction = &h->store.fraction[start];
    in.kn_bond = &h->store.kn[start];
    in.ks_bond = &h->store.ks[start];
    in.cn_bond = &h->store.cn[start];
    in.cs_bond = &h->store.cs[start];
    in.tension_bond = &h->store.tension[start];
    in.cohesion_bond = &h->store.cohesion[start];
    in.friction_bond = &h->store.friction[start];
    const bool inelastic = h->store.chunk_inelastic[start / mortar::kChunkSize] != 0;
    int flags;
    if (inelastic) {
      for (int k = 0; k < mortar::kInelasticValues; k++)
        in.inelastic[k] = &h->store.inelastic[k][start];
      in.laws_type = laws_type.data();
      in.strength_type = strength_type.data();
      in.kn_type = in.ks_type = zero_type.data();
      flags = mortar::laws_pass<DAMPED, true>(in, count, h->store.chunk_type[start / mortar::kChunkSize],
                                              out);
      in.strength_type = no_strength;
      in.kn_type = in.ks_type = no_types;
      h->dissipated += out.dissipated_sum(count);
    } else {
      flags = mortar::law_pass<DAMPED, true, true, false>(in, count, 0, out);
    }
    if (flags & mortar::LawChunk::nonfinite)
      for (int c = 0; c < count; c++)
        if (rows[3 * c + 2] > 0 && !std::isfinite(out.fx[c] + out.fy[c] + h->store.us[start + c]))
          report_nonfinite(rows[3 * c], rows[3 * c + 1], h->store.r0[start + c], h->store.us[start + c]);
    if (flags & mortar::LawChunk::broken)
      for (int c = 0; c < count; c++) {
        if (!out.failure[c]) continue;
        const int i = rows[3 * c], j = rows[3 * c + 1];
        if (!inelastic)    // the inelastic pass counted its breaks' energy already
          h->dissipated += mortar::brittle_release(out.fn_el[c], out.fs_el[c],
                                                   h->store.kn[start + c], h->store.ks[start + c]);
        double mid[3] = {0.5 * (x[i][0] + x[j][0]), 0.5 * (x[i][1] + x[j][1]),
                         0.5 * (x[i][2] + x[j][2])};
        domain->remap(mid);
        breaks.record({update->ntimestep, tag[i], tag[j], mid[0], mid[1], out.failure[c],
                       out.fn_el[c], out.fs_el[c], rows[3 * c + 2]});
        h->slot(i, h->store.slot[start + c])[TYPE] = 0.0;
        rows[3 * c + 2] = 0;
        h->store.slot[start + c] = -1;
        broke = true;
      }
    // forces and torques of local and ghost atoms, summed back to the
    // owners by the reverse communication
    mortar::add_forces(rows, count, out, fbuf[0], fbuf[maxfbuf]);
    for (int c = 0; c < count; c++) {
      if (rows[3 * c + 2] <= 0) continue;
      energy_ += out.energy[c];
      if (tally) {
        // del = x_i - x_j, as LAMMPS's bond style tallies it
        const int i = rows[3 * c], j = rows[3 * c + 1];
        const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
        virial[0] += -dx * out.fx[c];
        virial[1] += -dy * out.fy[c];
        virial[3] += -dx * out.fy[c];
      }
    }
  }
  h->store.advanced = true;
  if (broke) h->remove_broken();
}

/* A NaN or infinite bond force would spread silently through the system:
   stop with the two atoms, their positions and the bond's state. */

void FixMortar::report_nonfinite(int i, int j, double r0, double us)
{
  double **x = atom->x, **v = atom->v;
  int *tag = atom->tag;
  fail_one(format("fix %s mortar: non-finite force in bond %d-%d at step %lld: x%d = (%g, %g), "
                  "x%d = (%g, %g), v%d = (%g, %g), v%d = (%g, %g), r0 = %g, us = %g; the time "
                  "step may be too large or the particles coincide",
                  id, tag[i], tag[j], (long long) update->ntimestep, tag[i], x[i][0], x[i][1],
                  tag[j], x[j][0], x[j][1], tag[i], v[i][0], v[i][1], tag[j], v[j][0], v[j][1],
                  r0, us));
}

/* Stop at the first atom whose position, velocity, force, angular velocity
   or torque is NaN or infinite, naming it, rather than carry on silently. */

void FixMortar::check_finite()
{
  double **const states[mortar::kCheckedStates] = {atom->x, atom->v, atom->f, atom->omega,
                                                   atom->torque};
  int which = 0;
  const int i = mortar::first_nonfinite_atom(atom->nlocal, states, which);
  if (i >= 0)
    fail_one(mortar::nonfinite_atom_message(id, atom->tag[i], which, states[which][i],
                                            update->ntimestep, dtcrit_value));
}

/* ---- breaks ------------------------------------------------------------ */

void FixMortar::process_breaks()
{
  long long all[2];
  breaks.process(world, all);
  h->broken_tension += all[0];
  h->broken_shear += all[1];
}

void FixMortar::refresh_local_array()
{
  array_local = breaks.refresh_rows(size_local_rows);
}

/* ---- counts and critical time step ------------------------------------ */

bigint FixMortar::count_intact() const
{
  bigint mine = 0, all = 0;
  for (int i = 0; i < atom->nlocal; i++) mine += h->bonds_of(i);
  MPI_Allreduce(&mine, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  return all;
}

/* Element-by-element bound (docs/theory.md), as in the LAMMPS fix. */

double FixMortar::critical_timestep()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  if (atom->nmax > maxcoord) {
    maxcoord = atom->nmax;
    memory->destroy(coordination);
    memory->create(coordination, maxcoord, "mortar:coordination");
  }
  std::fill(coordination, coordination + nall, 0.0);
  for (int i = 0; i < nlocal; i++)
    for (int m = 0; m < h->bonds_of(i); m++) {
      const int j = atom->map(static_cast<int>(h->slot(i, m)[PARTNER]));
      if (j < 0) continue;
      coordination[i] += 1.0;
      coordination[j] += 1.0;
    }
  commflag = COMM_COORD;
  comm->reverse_comm_fix(this);
  comm->forward_comm_fix(this);
  commflag = COMM_FORCE;

  double *rmass = atom->rmass;
  auto each_bond = [&](auto visit) {
    for (int i = 0; i < nlocal; i++)
      for (int m = 0; m < h->bonds_of(i); m++) {
        const double *b = h->slot(i, m);
        int j = atom->map(static_cast<int>(b[PARTNER]));
        if (j < 0) continue;
        j = domain->closest_image(i, j);
        visit(i, j, b[R0], springs_of(static_cast<int>(b[TYPE]), rmass[i], rmass[j], b[R0]));
      }
  };
  const double omega2 =
      mortar::max_bond_omega_squared(each_bond, atom->rmass, atom->radius, coordination);
  double all = 0.0;
  MPI_Allreduce(&omega2, &all, 1, MPI_DOUBLE, MPI_MAX, world);
  return mortar::critical_timestep_of(all);
}

void FixMortar::check_timestep()
{
  const double dtc = critical_timestep();
  dtcrit_value = dtc;
  dtcrit_step = update->ntimestep;

  const bigint intact = count_intact();
  const mortar::TimestepVerdict v = mortar::judge_timestep(
      id, static_cast<long long>(intact), static_cast<long long>(h->broken_tension + h->broken_shear),
      update->dt, dtc, coeff, atom->radius, atom->nlocal, dtcheck, world);
  // decks that loop over short runs (LIGGGHTS has no fix halt) would repeat
  // the same line at every setup: print it when it changes
  if (v.report != last_setup_message) message(v.report);
  last_setup_message = v.report;
  if (v.stop) fail_all(v.problem);
  if (!v.problem.empty() && comm->me == 0) error->warning(FLERR, v.problem.c_str());
}

double FixMortar::compute_scalar()
{
  double all = 0.0;
  MPI_Allreduce(&energy_, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

double FixMortar::compute_vector(int n)
{
  process_breaks();    // collective, like every caller of compute_vector
  switch (n) {
    case 0: return static_cast<double>(count_intact());
    case 1: return static_cast<double>(h->broken_tension + h->broken_shear);
    case 2: return static_cast<double>(h->broken_tension);
    case 3: return static_cast<double>(h->broken_shear);
    case 4:
      if (dtcrit_step != update->ntimestep) {
        dtcrit_value = critical_timestep();
        dtcrit_step = update->ntimestep;
      }
      return dtcrit_value;
    case 6: {
      double all = 0.0;
      MPI_Allreduce(&h->dissipated, &all, 1, MPI_DOUBLE, MPI_SUM, world);
      return all;
    }
    case 7: {
      const bigint mine = h->inelastic_bonds();
      bigint all = 0;
      MPI_Allreduce(const_cast<bigint *>(&mine), &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
      return static_cast<double>(all);
    }
  }
  return 0.0;
}

/* Global restart record: format version, types, then per type the
   coefficients (mortar_coeff.h); the bonds and the break counters are in
   fix MORTAR_HISTORY's records. */

void FixMortar::write_restart(FILE *fp)
{
  process_breaks();    // every rank writes its part of the restart: collective
  if (comm->me != 0) return;
  std::vector<double> list;
  list.push_back(4.0);    // format version (4: the coefficients of the inelastic laws)
  list.push_back(nbondtypes);
  for (int t = 1; t <= nbondtypes; t++) {
    double row[mortar::kCoeffDoubles];
    mortar::pack_coeff(coeff[t], row);
    list.insert(list.end(), row, row + mortar::kCoeffDoubles);
  }
  const int size = static_cast<int>(list.size() * sizeof(double));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list.data(), sizeof(double), list.size(), fp);
}

void FixMortar::restart(char *buf)
{
  const double *list = reinterpret_cast<double *>(buf);
  if (list[0] != 4.0)
    fail_all(format("fix %s mortar: the restart file's fix mortar record has an unknown format "
                    "(written by another version of liggghts-mortar)", id));
  const int ntypes = static_cast<int>(list[1]);
  if (ntypes != nbondtypes)
    fail_all(format("fix %s mortar: the restart file has %d bond types, this fix %d: give "
                    "'bondtypes %d'", id, ntypes, nbondtypes, ntypes));
  try {
    for (int t = 1; t <= nbondtypes; t++)
      coeff[t] = mortar::unpack_coeff(list + 2 + mortar::kCoeffDoubles * (t - 1));
  } catch (mortar::InputError &e) {
    fail_all(format("fix %s mortar: %s", id, e.what()));
  }
}

/* ---- communication ------------------------------------------------------ */

int FixMortar::pack_comm(int n, int *list, double *buf, int, int *)
{
  for (int k = 0; k < n; k++) buf[k] = coordination[list[k]];
  return 1;
}

void FixMortar::unpack_comm(int n, int first, double *buf)
{
  for (int k = 0; k < n; k++) coordination[first + k] = buf[k];
}

int FixMortar::pack_reverse_comm(int n, int first, double *buf)
{
  if (commflag == COMM_COORD) {
    for (int k = 0; k < n; k++) buf[k] = coordination[first + k];
    return 1;
  }
  int m = 0;
  for (int k = first; k < first + n; k++) {
    buf[m++] = fbuf[k][0];
    buf[m++] = fbuf[k][1];
    buf[m++] = fbuf[maxfbuf + k][2];
  }
  return 3;
}

void FixMortar::unpack_reverse_comm(int n, int *list, double *buf)
{
  if (commflag == COMM_COORD) {
    for (int k = 0; k < n; k++) coordination[list[k]] += buf[k];
    return;
  }
  int m = 0;
  for (int k = 0; k < n; k++) {
    const int j = list[k];
    fbuf[j][0] += buf[m++];
    fbuf[j][1] += buf[m++];
    fbuf[maxfbuf + j][2] += buf[m++];
  }
}

double FixMortar::memory_usage()
{
  return
         static_cast<double>(maxfbuf) * 6 * sizeof(double) +
         static_cast<double>(maxcoord) * sizeof(double) +
         breaks.memory_usage();
}

}    // namespace mortar_liggghts
