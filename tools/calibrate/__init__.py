"""tools/calibrate: virtual uniaxial tension and compression tests on a
packing (the compression deck with -var packing random) -> E, nu, ft, fc,
and adjustment of the concrete bond coefficients towards targets.

    cd tools && python3 -m calibrate [--small] [--iter N] [--np 2]
                                     [--target E=27.5e9 nu=0.2 ft=2.5e6 fc=30e6]
                                     [--write ../inputs/materials/calibrated.in]

See docs/materials.md.
"""
