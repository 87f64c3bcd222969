#!/usr/bin/env bash
# mortar/harmonic bond-time ratio on Debian 12 (this machine) and Debian 13
# (the chroot of tools/make-trixie-chroot.sh), measured by bench_bonds.py
# (~100k bonds, 1 rank, 2000 steps, fastest of 3 interleaved runs) in
# ROUNDS rounds alternating between the two platforms, so that a change of
# machine load hits both.  Writes docs/figures/bench_platforms.json (every
# round's results) and prints the median and range of the ratio per platform.
# Per platform: the ratio of the fastest mortar to the fastest harmonic Bond
# time over all rounds (the method of docs/benchmarks.md: load only slows a
# run down), and the median and range of the per-round ratios.
#   bash tools/bench/bench_platforms.sh [ROUNDS]      (default 5; as root)
#   bash tools/bench/bench_platforms.sh --summary     (the summary of the JSON again)
# Needs build/ on the host and the chroot's /root/mortar/build (make them with
# `bash tools/setup.sh` and `bash tools/make-trixie-chroot.sh run` or `test`).
set -euo pipefail
cd "$(dirname "$0")/../.."
ROUNDS="${1:-5}"
OUT=docs/figures/bench_platforms.json
summary() {
  /usr/bin/python3 - "$1" <<'PY'
import json, statistics, sys
d = json.load(open(sys.argv[1]))
for plat in ("debian12", "debian13"):
    runs = d[plat]["runs"]
    h = min(r["results"]["harmonic"]["ns_bond_step"] for r in runs)
    m = min(r["results"]["mortar"]["ns_bond_step"] for r in runs)
    ratios = [r["ratio"] for r in runs]
    print(f"{plat}: fastest mortar {m:.2f} / fastest harmonic {h:.2f} ns/bond/step = {m / h:.2f}; "
          f"per round median {statistics.median(ratios):.2f}, range {min(ratios):.2f}-{max(ratios):.2f} "
          f"({len(runs)} rounds, {d['date']}, load average at the end {' '.join(d['loadavg'])})")
PY
}
if [ "$ROUNDS" = --summary ]; then summary "$OUT"; exit 0; fi
CHROOT="${MORTAR_TRIXIE_ROOT:-/var/lib/mortar/trixie}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for r in $(seq 1 "$ROUNDS"); do
  /usr/bin/python3 tools/bench/bench_bonds.py --variants '' --json "$tmp/debian12.$r.json" | tail -1
  bash tools/make-trixie-chroot.sh exec env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
       OMP_NUM_THREADS=1 python3 tools/bench/bench_bonds.py --variants '' --json "/tmp/debian13.$r.json" | tail -1
  mv "$CHROOT/tmp/debian13.$r.json" "$tmp/"
done
/usr/bin/python3 - "$tmp" "$OUT" "$ROUNDS" <<'PY'
import json, statistics, sys, glob, os, time
tmp, out, rounds = sys.argv[1], sys.argv[2], int(sys.argv[3])
res = {}
for plat in ("debian12", "debian13"):
    runs = [json.load(open(os.path.join(tmp, f"{plat}.{r}.json"))) for r in range(1, rounds + 1)]
    ratios = [x["ratio"] for x in runs]
    res[plat] = {"ratio_median": statistics.median(ratios), "ratio_min": min(ratios),
                 "ratio_max": max(ratios), "ratios": ratios, "runs": runs}
res["date"] = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
res["loadavg"] = open("/proc/loadavg").read().split()[:3]
json.dump(res, open(out, "w"), indent=1)
print("wrote", out)
PY
summary "$OUT"
