"""Issue 12, part 4: the time-to-solution options of in.compression
(docs/speed_vs_error.md "Time to solution"), on the small range-1.5 specimen
with the calibrated concrete, one rank per run.

* density scaling is a time scaling: masses x 4 at 0.1 /s is the run at
  0.2 /s with dt x 2, the same steps and, up to the peak, the same curve (to
  round-off: the equations of motion are invariant under t -> 2 t with
  m -> 4 m, damping ratios and weights kept);
* the chosen option (a rate that slows down at the first broken bond, and
  dtfrac 0.8): fc, the strain at the peak, the drop and the post-peak curve
  within the documented bounds against the constant near-peak rate at dtfrac
  0.5 (here 0.8 -> 0.2 /s against 0.2 /s: 4 x the rates of the documented
  option 0.2 -> 0.05 /s, so that the test fits its budget; the inertial error
  grows with the rate);
* emult stops the loading at the first check (every nbonds = 200 steps) past
  emult x the strain at the peak;
* bad values of the new deck variables stop the deck with an ERROR naming
  the variable.
"""
import concurrent.futures
import re
import sys

import numpy as np
import pytest

import mortar_testlib as mt  # (puts tools/ on the path)

sys.path.insert(0, str(mt.ROOT / "tools" / "bench"))
import time_to_solution as tts  # noqa: E402

DECK = mt.ROOT / "inputs" / "compression" / "in.compression"
# the documented bounds of the chosen option (docs/speed_vs_error.md): tight
# on the peak; loose on the post-peak curve, whose drop moves with any
# perturbation of one realisation's failure (a change of dt alone moves it)
BOUND_FC = 0.01
BOUND_STRAIN = 0.02
BOUND_DROP = 0.25       # shift of the strain at half the peak on the way down / eps_p
BOUND_POST_RMS = 0.5    # RMS of (stress - reference) / fc over [eps_p, 1.5 eps_p]


def _runs(cases, tmp_path):
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as ex:
        return list(ex.map(lambda c: tts.run_case(c, True, 1, tmp_path / c.name), cases))


def _log(run):
    return (mt.Path(run["dir"]) / "log.lammps").read_text()


def test_density_scaling_is_a_time_scaling(tmp_path):
    base, scaled = _runs([tts.Case("m1", "m1", 0.2), tts.Case("m4", "m4", 0.1, {"mscale": 4})],
                         tmp_path)
    assert scaled["steps"] == base["steps"]
    dts = [float(re.search(r"; dt = ([-+.\deE]+) s", _log(r)).group(1)) for r in (base, scaled)]
    assert dts[1] / dts[0] == pytest.approx(2.0, rel=1e-9)
    a, b = tts.curve(base), tts.curve(scaled)
    ipk = int(np.argmax(a[:, 1]))
    np.testing.assert_allclose(b[:ipk + 1, 0], a[:ipk + 1, 0], rtol=0, atol=1e-12)
    assert np.max(np.abs(b[:ipk + 1, 1] - a[:ipk + 1, 1])) < 1e-6 * a[ipk, 1]
    assert scaled["fc_Pa"] == pytest.approx(base["fc_Pa"], rel=1e-6)


def test_rate_switch_at_first_break_within_documented_bound(tmp_path):
    ref, sw = _runs([tts.Case("ref", "ref", 0.2),
                     tts.Case("sw", "sw", 0.8, {"rslow": 0.2, "dtfrac": 0.8}, near_peak_rate=0.2)],
                    tmp_path)
    err = tts.errors(sw, ref, tts.curve(ref), tts.curve(sw))
    assert abs(err["fc_err"]) < BOUND_FC, err
    assert abs(err["strain_err"]) < BOUND_STRAIN, err
    assert abs(err["drop_err"]) < BOUND_DROP, err
    assert err["post_rms"] < BOUND_POST_RMS, err
    assert sw["steps"] < 0.5 * ref["steps"]       # and it is a speed-up
    # the switch came with the first broken bonds, before the peak
    assert 0.5 * sw["strain_at_peak"] < sw["switch_strain"] < sw["strain_at_peak"]
    assert 1 <= int(re.search(r"rate switch to \S+ /s at step \d+, strain \S+, stress \S+ MPa, "
                              r"broken bonds (\d+)", _log(sw)).group(1))
    # the peak is that of calibrated concrete, loaded through failure
    assert 20e6 < ref["fc_Pa"] < 40e6
    for run, rate in ((ref, 0.2), (sw, 0.2)):
        m = re.search(r"reached 1.5 x the strain at the peak at step \d+, strain (\S+): peak stress "
                      r"\S+ MPa at strain (\S+), stress (\S+) MPa", _log(run))
        assert m, run["dir"]
        end, epk = float(m.group(1)), float(m.group(2))
        assert epk == pytest.approx(run["strain_at_peak"], rel=1e-4)
        dt = float(re.search(r"; dt = ([-+.\deE]+) s", _log(run)).group(1))
        # stopped at the first halt check (every 200 steps) past 1.5 eps_p
        assert 0 <= end - 1.5 * epk <= 1.01 * rate * dt * 200 + 1e-4 * epk
        assert float(m.group(3)) < 0.5 * run["fc_Pa"] / 1e6   # failed: the stress has dropped


BAD = [
    ("rate", "0", "rate = 0"),
    ("dtfrac", "0", "dtfrac = 0"),
    ("dtfrac", "1.5", "dtfrac = 1.5"),
    ("emult", "1", "emult = 1"),
    ("emult", "0.5", "emult = 0.5"),
    ("rslow", "-0.1", "rslow = -0.1"),
    ("rslow", "0.2", "rslow = 0.2"),      # faster than the rate 0.1
    ("swbreak", "0", "swbreak = 0"),
    ("mscale", "0", "mscale = 0"),
    ("mscale", "-4", "mscale = -4"),
    ("cundall", "1", "cundall = 1"),
    ("cundall", "-0.2", "cundall = -0.2"),
    ("rpost", "-0.1", "rpost = -0.1"),
    ("rpost", "0.1", "rpost = 0.1"),      # without rslow
    ("tts", "2", "tts = 2"),
]


@pytest.mark.parametrize("name,value,text", BAD, ids=[f"{n}={v}" for n, v, _ in BAD])
def test_bad_value_stops_the_deck(tmp_path, name, value, text):
    run = mt.run_lammps(None, tmp_path, input_path=DECK, check=False, timeout=60,
                        variables=dict(packing="random", range=1.5, small=1,
                                       sdir=mt.ROOT / "inputs" / "compression", **{name: value}))
    msg = mt.error_message(run.stdout + "\n" + run.log)
    assert msg is not None and run.returncode != 0, run.stdout[-2000:]
    assert msg.startswith(f"ERROR: in.compression: {text}") and "must" in msg, msg
    assert "Loop time" not in run.log      # stopped before any run


def test_tts_preset_sets_the_documented_option(tmp_path):
    """-var tts 1: dt = 0.8 dt_crit and the platens at 0.2 /s after the start-up
    ramp (checked on a short run: emax 4e-5, the ramp ends at 2.5e-5)."""
    run = mt.run_lammps(None, tmp_path, input_path=DECK, timeout=120,
                        variables=dict(packing="random", range=1.5, small=1, tts=1, emax=4e-5,
                                       sdir=mt.ROOT / "inputs" / "compression"))
    dt = float(re.search(r"; dt = ([-+.\deE]+) s", run.log).group(1))
    dtc = float(re.search(r"critical dt \(stiffest bond, rotations included\) = ([-+.\deE]+)",
                          run.log).group(1))
    assert dt / dtc == pytest.approx(0.8, rel=1e-5)      # dt_crit printed to 6 digits
    e = np.unique(np.loadtxt(tmp_path / "stress_strain.txt", ndmin=2)[:, 0])  # (the last run 0 repeats a row)
    rate = (e[-1] - e[-2]) / (50 * dt)                    # one row every 50 steps
    assert rate == pytest.approx(0.2, rel=1e-6)
