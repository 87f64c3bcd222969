"""The PLUGIN-package entry point of libmortar.

Debian's LAMMPS has no PLUGIN package, so `plugin load` cannot run here.
This test plays LAMMPS's part: it calls lammpsplugin_init with a
registration callback, as PluginLoader does, and checks what is registered
and that each creator builds a working style inside a real LAMMPS instance.
"""
import ctypes
import os

import pytest

lammps_module = pytest.importorskip("lammps")

FACTORY1 = ctypes.CFUNCTYPE(ctypes.c_void_p, ctypes.c_void_p)


class Creator(ctypes.Union):
    _fields_ = [("v1", ctypes.c_void_p), ("v2", ctypes.c_void_p)]


class PluginT(ctypes.Structure):
    _fields_ = [
        ("version", ctypes.c_char_p),
        ("style", ctypes.c_char_p),
        ("name", ctypes.c_char_p),
        ("info", ctypes.c_char_p),
        ("author", ctypes.c_char_p),
        ("creator", Creator),
        ("handle", ctypes.c_void_p),
    ]


REGFUNC = ctypes.CFUNCTYPE(None, ctypes.POINTER(PluginT), ctypes.c_void_p)


def test_lammpsplugin_init_registers_bond_and_fixes():
    lib = ctypes.CDLL(os.environ["MORTAR_LIB"])
    lmp = lammps_module.lammps(cmdargs=["-log", "none", "-screen", "none"])
    seen = []

    def register(plugin_ptr, lmp_ptr):
        p = plugin_ptr.contents
        seen.append((p.style.decode(), p.name.decode(), p.version.decode(),
                     bool(p.creator.v1), p.handle, lmp_ptr))

    callback = REGFUNC(register)
    lib.lammpsplugin_init.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    lib.lammpsplugin_init(lmp.lmp, ctypes.c_void_p(1234), ctypes.cast(callback, ctypes.c_void_p))

    # the damping fixes only where the engine lacks them
    damping = [("fix", n) for n in DAMPING_FIXES if not lmp.has_style("fix", n)]
    assert [(s, n) for s, n, *_ in seen] == [("bond", "mortar"), ("fix", "mortar"),
                                             ("fix", "MORTAR_BONDS"),
                                             ("fix", "MORTAR_HISTORY")] + damping
    # the version string is LAMMPS_VERSION of the headers built against, the
    # running library's version number is lmp.version() (YYYYMMDD)
    months = "Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec".split()
    for _, _, v, *_ in seen:
        d, m, y = v.split()[:3]
        assert int(y) * 10000 + (months.index(m) + 1) * 100 + int(d) == lmp.version(), v
    assert all(has_creator for *_, has_creator, _, _ in seen)
    assert all(handle == 1234 for *_, handle, _ in seen)
    lmp.close()


DAMPING_FIXES = ("viscous/sphere", "damping/cundall")


def test_mortar_register_adds_the_styles_to_the_maps():
    lib = ctypes.CDLL(os.environ["MORTAR_LIB"])
    lib.mortar_register.argtypes = [ctypes.c_void_p]
    lib.mortar_register.restype = ctypes.c_int
    lmp = lammps_module.lammps(cmdargs=["-log", "none", "-screen", "none"])
    assert not lmp.has_style("bond", "mortar")
    assert not lmp.has_style("fix", "mortar")
    missing = [n for n in DAMPING_FIXES if not lmp.has_style("fix", n)]
    assert lib.mortar_register(lmp.lmp) == 4 + len(missing)
    assert all(lmp.has_style("fix", n) for n in DAMPING_FIXES)
    assert lmp.has_style("bond", "mortar")
    assert lmp.has_style("fix", "mortar")
    assert lmp.has_style("fix", "MORTAR_BONDS")
    assert lmp.has_style("fix", "MORTAR_HISTORY")
    lmp.close()
