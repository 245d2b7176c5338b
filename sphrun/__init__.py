"""sphrun — batch Smoothed Particle Hydrodynamics for impact and solid mechanics.

Driven by LS-DYNA-style keyword decks (``.k``) or the equivalent YAML decks.
See ``docs/architecture.md`` for the data flow: deck -> model -> solver -> writers -> post, and
``docs/python-api.md`` for this notebook API::

    import sphrun
    r = sphrun.run("decks/taylor_bar.yaml", set={"SPHRUN_SPH_CYLINDER.PITCH": 2.5}, endtim=3e-5,
                   outdir="tb.out", overwrite=True)
    r.histories["glstat"]           # pandas DataFrame of glstat.csv
    r.histories.point("head")       # nodout rows of one history point
    r.fields[-1]                    # the last field state (meshio Mesh)
    r.metrics["head_ux_max"], r.run_info["stop_reason"]
    again = sphrun.open_run("tb.out")

Importing sphrun is cheap: each function imports what it needs when called. It sets two defaults in
the environment, before Numba loads its threading layer: ``OMP_WAIT_POLICY=PASSIVE`` and
``GOMP_SPINCOUNT=30000`` (threads spin briefly, then sleep), unless the user chose a layer or wait
policy (:mod:`sphrun.parallel`).
"""

from .parallel import configure as _configure_threads

__version__ = "0.1.0"

_configure_threads()

__all__ = ["run", "open_run", "read_deck", "check", "compare", "__version__"]


def run(deck, set=None, endtim=None, outdir=None, **options):
    """Run ``deck`` (a .k or .yaml path); returns a :class:`sphrun.post.result.Result` of its output
    folder. ``set``: ``{"CARD.FIELD": value}`` overrides (as ``--set``); ``endtim``: as ``--endtim``;
    ``outdir``: default ``<deck stem>.out/`` in the current directory; ``options``: ``overwrite``,
    ``threads``, ``fields``, ``params``, ``lenient``, ``observer`` (see :func:`sphrun.api.run`)."""
    from .api import run_result

    return run_result(deck, set=set, endtim=endtim, outdir=outdir, **options)


def open_run(folder):
    """The output folder of an earlier run as a :class:`sphrun.post.result.Result`."""
    from .post.result import open_run as _open

    return _open(folder)


def read_deck(path, params=None):
    """Read a deck (``*INCLUDE`` and ``*PARAMETER`` resolved) into a :class:`sphrun.deck.Deck`."""
    from .deck import load_deck

    return load_deck(path, params)


def check(deck, set=None, params=None, lenient=False) -> dict:
    """What ``sphrun check --json`` reports about a deck, as a dict."""
    from .api import check as _check, set_list

    return _check(deck, set_list(set), params, lenient)


def compare(runs, ref, quantities=None, paper=False):
    """``sphrun compare`` as a pandas DataFrame (rows ``run, quantity, value, ref_value, error_pct, unit``)."""
    from .api import compare_frame

    return compare_frame(runs, ref, quantities, paper)
