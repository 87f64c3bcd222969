"""tools/scenes: deterministic disc-packing scene builder for the mortar decks.

    python3 -m scenes build SCENE [--small] [--seed N] [--psd SPEC] [--packing random|hex] [-o DIR]
    python3 -m scenes all [-o inputs]       every scene, default and small, into inputs/<deck>/
    python3 -m scenes info DATAFILE         statistics stored in a data file

(run from tools/, or with PYTHONPATH=tools).  See docs/scenes.md.
"""
from .builder import build, write  # noqa: F401
from .scenes import AT, BT, DECK_OF, DEFAULTS  # noqa: F401
