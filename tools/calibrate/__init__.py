"""tools/calibrate: virtual uniaxial tension and compression tests on a
packing (the compression deck with -var packing random) -> E, nu, ft, fc,
and adjustment of the concrete bond coefficients towards targets.

    cd tools && python3 -m calibrate [--small] [--iter N] [--np 2]
                                     [--target E=27.5e9 nu=0.2 ft=2.5e6 fc=30e6]
                                     [--write ../inputs/materials/calibrated.in]

    cd tools && python3 -m calibrate steel|interface|joints [--np N] [--record FILE]
        the virtual tests of the steel (in.steel), the steel-concrete
        interface (in.pullout) and the masonry joints (in.couplet) of
        inputs/materials/virtual/, against closed-form targets
        (calibration.<kind>.json; virtual.py)
    python3 -m calibrate figures     docs/figures/materials_*.png from those records
    python3 -m calibrate rcwalls     the small RC walls with the table and variants
                                     (docs/figures/rc_walls_materials.json; rcwalls.py)

See docs/materials.md.
"""
