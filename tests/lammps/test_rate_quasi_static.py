"""Issue 12, part 3: the calibration's loading is quasi-static. The small
range-1.5 specimen with the calibrated concrete (inputs/materials/
calibrated.r15.in), in direct tension and in compression, at the
calibration's strain rate 0.1 /s and at a quarter of it: the peaks differ by
less than 3 % (tools/bench/rate_study.py runs the same study on any
specimen; docs/materials.md quotes the default specimen's)."""
import sys

import mortar_testlib as mt  # (puts tools/ on the path)

sys.path.insert(0, str(mt.ROOT / "tools" / "bench"))
import rate_study  # noqa: E402


def test_peaks_within_3_percent_at_a_quarter_of_the_rate():
    res = rate_study.study(range_=1.5, small=True, rate=0.1, np_=2)
    rows = {r["key"]: r for r in res["rows"]}
    for key in ("ft", "fc", "ft_net_notched"):   # the three tests of the calibration
        assert abs(rows[key]["change"]) < 0.03, (key, rows[key])
    # the tests did load the specimen to failure: peaks of calibrated concrete
    assert 1.5e6 < rows["ft"]["slow"] < 4.0e6
    assert rows["fc"]["slow"] > 8 * rows["ft"]["slow"]
