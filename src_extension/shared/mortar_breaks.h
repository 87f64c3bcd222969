// Bond breaks as both fix mortar adapters (LAMMPS, LIGGGHTS) record and
// report them: the record, its row of the fix's local array (`breaks N`),
// and the breakage log, which must not depend on the number of MPI ranks.
// Engine-independent: plain C++11 and MPI, no engine types.
#ifndef MORTAR_BREAKS_H
#define MORTAR_BREAKS_H

#include <mpi.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace mortar {

// One broken bond. Column order of the local array and of the log.
struct BreakRecord {
  long long step;
  long long id1, id2;    // atom IDs, the bond's owner first
  double x, y;           // midpoint of the two centres at the break
  int mode;              // 1 tension, 2 shear (mortar::Failure)
  double fn, fs;         // elastic normal and tangential force at the break
  int type;              // bond type
};

constexpr int kBreakColumns = 9;
constexpr const char *kBreakLogHeader = "# step id1 id2 x y mode fn fs type\n";

inline void to_row(const BreakRecord &b, double *row)
{
  row[0] = static_cast<double>(b.step);
  row[1] = static_cast<double>(b.id1);
  row[2] = static_cast<double>(b.id2);
  row[3] = b.x;
  row[4] = b.y;
  row[5] = b.mode;
  row[6] = b.fn;
  row[7] = b.fs;
  row[8] = b.type;
}

// Tension and shear breaks in the records of all ranks (collective).
inline void count_modes(const std::vector<BreakRecord> &records, MPI_Comm world,
                        long long all[2])
{
  long long mine[2] = {0, 0};
  for (const BreakRecord &b : records) mine[b.mode == 1 ? 0 : 1]++;
  MPI_Allreduce(mine, all, 2, MPI_LONG_LONG, MPI_SUM, world);
}

// The rows of all ranks' records on rank 0, sorted by (step, id1, id2),
// so that their order does not depend on the rank count; empty on the
// other ranks (collective).
inline std::vector<double> gather_sorted_rows(const std::vector<BreakRecord> &records,
                                              MPI_Comm world)
{
  int me = 0, nprocs = 1;
  MPI_Comm_rank(world, &me);
  MPI_Comm_size(world, &nprocs);
  std::vector<double> packed(records.size() * kBreakColumns);
  for (size_t r = 0; r < records.size(); r++) to_row(records[r], &packed[r * kBreakColumns]);
  int count = static_cast<int>(packed.size());
  std::vector<int> counts(nprocs), offsets(nprocs, 0);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  std::vector<double> gathered(1);    // never empty: data() must be a valid buffer
  int total = 0;
  if (me == 0) {
    for (int p = 1; p < nprocs; p++) offsets[p] = offsets[p - 1] + counts[p - 1];
    total = offsets.back() + counts.back();
    gathered.resize(std::max(1, total));
  }
  MPI_Gatherv(packed.data(), count, MPI_DOUBLE, gathered.data(), counts.data(), offsets.data(),
              MPI_DOUBLE, 0, world);
  if (me != 0) return std::vector<double>();

  const int nrows = total / kBreakColumns;
  std::vector<int> order(nrows);
  for (int r = 0; r < nrows; r++) order[r] = r;
  const double *base = gathered.data();
  std::sort(order.begin(), order.end(), [base](int a, int b) {
    const double *ra = base + a * kBreakColumns, *rb = base + b * kBreakColumns;
    return std::lexicographical_compare(ra, ra + 3, rb, rb + 3);
  });
  std::vector<double> sorted(total);
  for (int r = 0; r < nrows; r++)
    std::copy(base + order[r] * kBreakColumns, base + (order[r] + 1) * kBreakColumns,
              sorted.begin() + r * kBreakColumns);
  return sorted;
}

// One line of the breakage log (columns of kBreakLogHeader).
inline void write_break_line(FILE *fp, const double *row)
{
  std::fprintf(fp, "%lld %lld %lld %.10g %.10g %s %.10g %.10g %d\n",
               static_cast<long long>(row[0]), static_cast<long long>(row[1]),
               static_cast<long long>(row[2]), row[3], row[4],
               row[5] == 1.0 ? "tension" : "shear", row[6], row[7], static_cast<int>(row[8]));
}

// Append the records of all ranks to the log held open by rank 0 (fp may
// be null elsewhere; collective).
inline void write_break_log(FILE *fp, const std::vector<BreakRecord> &records, MPI_Comm world)
{
  const std::vector<double> rows = gather_sorted_rows(records, world);
  if (!fp) return;
  for (size_t r = 0; r < rows.size(); r += kBreakColumns) write_break_line(fp, &rows[r]);
  std::fflush(fp);
}

// The breaks of one fix mortar between the step they happen and the moment
// somebody looks (output steps, local-array refreshes, the end of a run):
// each rank keeps its own records until then, so that no step needs a
// global reduction. `process` (collective) counts them, appends them to the
// breakage log and, if the fix has a local array of breaks, keeps them for
// it until `refresh_rows`.
class BreakBook {
 public:
  BreakBook() = default;
  BreakBook(const BreakBook &) = delete;
  BreakBook &operator=(const BreakBook &) = delete;
  ~BreakBook()
  {
    if (log_) std::fclose(log_);
  }

  // Log the breaks to `path`, written by the rank with `writer` set (call
  // on every rank). An empty string on success, otherwise the system's
  // reason why the file cannot be opened.
  std::string log_to(const std::string &path, bool append, bool writer)
  {
    logging_ = true;
    if (!writer) return std::string();
    log_ = std::fopen(path.c_str(), append ? "a" : "w");
    if (!log_) return std::strerror(errno);
    if (!append) std::fputs(kBreakLogHeader, log_);
    return std::string();
  }
  void keep_rows(bool keep) { keep_rows_ = keep; }

  void record(const BreakRecord &b) { pending_.push_back(b); }

  // New breaks of all ranks since the last call: all[0] tension, all[1]
  // shear (collective).
  void process(MPI_Comm world, long long all[2])
  {
    count_modes(pending_, world, all);
    if (all[0] + all[1] == 0) return;
    if (logging_) write_break_log(log_, pending_, world);
    if (keep_rows_) window_.insert(window_.end(), pending_.begin(), pending_.end());
    pending_.clear();
  }

  // The breaks kept since the last refresh, as rows of kBreakColumns
  // values (this rank's), for the engine's local array.
  double **refresh_rows(int &nrows)
  {
    nrows = static_cast<int>(window_.size());
    values_.assign(std::max<size_t>(1, window_.size()) * kBreakColumns, 0.0);
    rows_.assign(std::max<size_t>(1, window_.size()), nullptr);
    for (size_t r = 0; r < rows_.size(); r++) rows_[r] = &values_[r * kBreakColumns];
    for (int r = 0; r < nrows; r++) to_row(window_[r], rows_[r]);
    window_.clear();
    return rows_.data();
  }

  double memory_usage() const { return static_cast<double>(values_.capacity()) * sizeof(double); }

 private:
  FILE *log_ = nullptr;
  bool logging_ = false, keep_rows_ = false;
  std::vector<BreakRecord> pending_, window_;
  std::vector<double> values_;
  std::vector<double *> rows_;
};

// Which atom state fix mortar's `check` looks at, in this order.
constexpr int kCheckedStates = 5;
constexpr const char *kCheckedStateNames[kCheckedStates] = {"position", "velocity", "force",
                                                            "angular velocity", "torque"};

// The first of n atoms one of whose states (`states[a][i]`, 3 values) is
// not finite, with `which` the state, or -1.
inline int first_nonfinite_atom(int n, double **const states[kCheckedStates], int &which)
{
  for (int i = 0; i < n; i++)
    for (int a = 0; a < kCheckedStates; a++) {
      const double *q = states[a][i];
      if (std::isfinite(q[0] + q[1] + q[2])) continue;
      which = a;
      return i;
    }
  return -1;
}

inline std::string nonfinite_atom_message(const std::string &fix_id, long long atom_id, int which,
                                          const double *q, long long step, double dt_crit)
{
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "fix %s mortar: atom %lld has a non-finite %s (%g, %g, %g) at step %lld; the "
                "time step may be too large (critical %.6g) or a force diverged",
                fix_id.c_str(), atom_id, kCheckedStateNames[which], q[0], q[1], q[2], step,
                dt_crit);
  return buf;
}

}    // namespace mortar

#endif
