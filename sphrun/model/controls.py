"""Global controls (``*CONTROL_TERMINATION/TIMESTEP/SPH/BULK_VISCOSITY/HOURGLASS/ENERGY``,
``*SPHRUN_CONTROL_SPH``) and the SPH formulation, each resolved once.

The formulation (CONTROL_SPH FORM) becomes ``Model.formulation``, the :class:`sphrun.sph.forms.FormSpec`
the pair loops read, decided here by :func:`sphrun.sph.forms.spec`:

* a model with SPH parts (a ``*PART`` whose section is a ``*SECTION_SPH``): a FORM sphrun does not
  run (4; 9, 10, 12, 13, 15, 16, out of scope; any other number) is a ModelError at
  CONTROL_SPH FORM (exit code 2, ``--lenient`` does not change it: the solver cannot run without a
  formulation), so ``sphrun check`` and ``sphrun run`` agree;
* a model without SPH parts: CONTROL_SPH has nothing to act on, as in LS-DYNA, which runs a pure
  FEM deck whatever its CONTROL_SPH says; FORM is accepted, recorded as having no effect, and
  ``Model.formulation`` is None.
"""

from __future__ import annotations

from ..deck import Entry
from ..errors import ModelError, Where
from ..sph import forms
from .context import Builder
from .model import Control


def control(b: Builder, has_sph: bool) -> tuple[Control, forms.FormSpec | None]:
    """The Control of the deck and the resolved formulation (None without SPH parts)."""
    d = b.deck
    term = d.first("CONTROL_TERMINATION")
    if term is None or not term["ENDTIM"] > 0.0:
        where = term.where_of("ENDTIM") if term else Where(d.source)
        raise ModelError("a termination time ENDTIM > 0 is required", where, "CONTROL_TERMINATION",
                         "ENDTIM", expected="*CONTROL_TERMINATION with ENDTIM > 0 (or --endtim T)")
    kw = {"endtim": term["ENDTIM"], "endcyc": term["ENDCYC"], "dtmin": term["DTMIN"],
          "endeng": term["ENDENG"]}
    _timestep(b, kw)
    _guards(b, kw)
    sph = d.first("CONTROL_SPH")
    formulation = None
    if sph is None and has_sph:
        b.note("no *CONTROL_SPH: its defaults apply (FORM 0, NCBS 1, IDIM 3)")
        formulation = formulation_of(b, None, has_sph)
    elif sph is not None:
        formulation = _control_sph(b, sph, has_sph, kw)
    diss = _dissipation(b, has_sph, formulation, kw)
    _correction_bound(b, has_sph, formulation, kw)
    _hourglass_type(b, formulation, kw)
    _viscosity(b, has_sph, kw, monaghan=diss == 0)
    hg = d.first("CONTROL_HOURGLASS")
    if hg is not None:
        kw.update(ihq=hg["IHQ"] or 1, qh=hg["QH"])
    en = d.first("CONTROL_ENERGY")
    if en is not None:
        kw.update(hgen=en["HGEN"], rwen=en["RWEN"])
    return Control(**kw), formulation


def formulation_of(b: Builder, sph: Entry | None, has_sph: bool) -> forms.FormSpec | None:
    """CONTROL_SPH FORM (0 without the card) as a FormSpec; see the module docstring for the rules."""
    form = sph["FORM"] if sph is not None else 0
    try:
        spec = forms.spec(form)
    except ValueError as exc:
        if has_sph:
            raise sph.error(str(exc), "FORM", expected=forms.EXPECTED, cls=ModelError) from None
        b.note(f"CONTROL_SPH FORM {form}: no effect, the model has no SPH parts (sphrun does not run this FORM: "
               "a deck with SPH parts is refused)")
        return None
    if sph is not None:
        b.note(f"CONTROL_SPH FORM {form}: {forms.FORM_NAMES[form]}")
    return spec if has_sph else None


def _timestep(b: Builder, kw: dict) -> None:
    ts = b.deck.first("CONTROL_TIMESTEP")
    tssfac = 0.9
    if ts is not None:
        tssfac = ts["TSSFAC"]
        if tssfac == 0.0:
            tssfac = 0.9
            b.note("CONTROL_TIMESTEP TSSFAC = 0 -> 0.90 (LS-DYNA's default)")
        if tssfac < 0.0:
            b.unsupported(ts, "TSSFAC", "TSSFAC < 0 (scale-factor curve)", ignorable=False)
        if ts["DT2MS"] != 0.0:
            b.unsupported(ts, "DT2MS", "mass scaling (DT2MS)")
        if ts["LCTM"]:
            b.unsupported(ts, "LCTM", "a maximum-time-step curve (LCTM)")
        kw.update(dtinit=ts["DTINIT"], erode=ts["ERODE"])
    else:
        b.note("no *CONTROL_TIMESTEP: TSSFAC = 0.90")
    kw["tssfac"] = tssfac


def _guards(b: Builder, kw: dict) -> None:
    """SPHRUN_CONTROL_GUARDS (defaults without the card) and the TSSFAC warning (docs/stops.md)."""
    g = b.deck.first("SPHRUN_CONTROL_GUARDS")
    if g is not None:
        if g["ERMAX"] > 0.0 and not g["ERMAX"] > max(g["ERMIN"], 1.0) or g["ERMIN"] >= 1.0:
            raise g.error(f"the energy-ratio band [ERMIN, ERMAX] = [{g['ERMIN']:g}, {g['ERMAX']:g}] must contain 1",
                          "ERMAX" if g["ERMIN"] < 1.0 else "ERMIN", expected="ERMIN < 1 < ERMAX (0 = no bound)",
                          cls=ModelError)
        kw.update(er_min=g["ERMIN"], er_max=g["ERMAX"], max_cycles=g["MAXCYC"])
    lo, hi = kw.get("er_min", 0.5), kw.get("er_max", 2.0)
    band = (f"[{lo:g}, {hi:g}]" if lo > 0 and hi > 0 else f"above {lo:g}" if lo > 0 else
            f"below {hi:g}" if hi > 0 else "off")
    b.note(f"run guards: the energy ratio must stay {band}, else stop 'energy'; more than "
           f"{kw.get('max_cycles', 1e8):g} cycles to ENDTIM at the current step stops 'dtmin' (0 = off; "
           "SPHRUN_CONTROL_GUARDS, docs/stops.md)")
    if kw["tssfac"] > 1.0:
        from ..log import warn

        ts = b.deck.first("CONTROL_TIMESTEP")
        where = ts.where_of("TSSFAC") if ts is not None else "--set"
        warn(f"{where}: TSSFAC = {kw['tssfac']:g} > 1 exceeds the stability limit of the explicit step; "
             "the run will likely blow up (it stops when the energy ratio leaves the guard band)")


def _control_sph(b: Builder, sph: Entry, has_sph: bool, kw: dict) -> forms.FormSpec | None:
    if sph["IDIM"] in (2, -2):
        raise sph.error("2D plane-strain and axisymmetric SPH (IDIM 2, -2) are not implemented yet",
                        "IDIM", expected="IDIM 3", cls=ModelError)
    formulation = formulation_of(b, sph, has_sph)
    for sec in b.deck.find("SECTION_SPH"):  # SECTION_SPH SPHKERN remarks: warn and run
        why = forms.kernel_conflict(sph["FORM"], sec["SPHKERN"])
        if why:
            from ..log import warn

            warn(f"{sec.where_of('SPHKERN')}: {why}")
            b.note(f"section {sec['SECID']}: {why}")
    if sph["BOXID"]:
        b.unsupported(sph, "BOXID", "SPH activation box (BOXID)")
    if sph["ISHIFT"]:
        b.unsupported(sph, "ISHIFT", "particle shifting (ISHIFT)")
    if sph["IAVIS"] == 1:
        b.unsupported(sph, "IAVIS", "the solid-element bulk viscosity for SPH (IAVIS = 1); sphrun uses "
                      "the Monaghan viscosity (IAVIS = 0)")
    kw.update(ncbs=sph["NCBS"], sph_death=sph["DT"], idim=sph["IDIM"], nmneigh=sph["NMNEIGH"],
              form=sph["FORM"], sph_start=sph["START"], maxv=sph["MAXV"], cont=sph["CONT"],
              deriv=sph["DERIV"], ini=sph["INI"], ierod=sph["IEROD"], icont=sph["ICONT"],
              iavis=sph["IAVIS"], isymp=sph["ISYMP"], ithk=sph["ITHK"])
    if sph["DERIV"] == 1:
        b.note("CONTROL_SPH DERIV = 1: the printed law is dimensionally inconsistent; sphrun "
               "implements the form documented in docs (sph-theory §6)")
    return formulation


def _dissipation(b: Builder, has_sph: bool, spec: forms.FormSpec | None, kw: dict) -> int:
    """SPHRUN_CONTROL_SPH DISS/RSETA: the SPH pair dissipation (docs/formulations.md, "Riemann
    dissipation"); FORM 7/8 use it in their own pair pass (sph.total_lagrangian.forces)."""
    ext = b.deck.first("SPHRUN_CONTROL_SPH")
    diss = ext["DISS"] if ext is not None else 0
    if diss == 0:
        return 0
    if not has_sph:
        b.note(f"SPHRUN_CONTROL_SPH DISS = {diss}: no effect, the model has no SPH parts")
        return 0
    eta = ext["RSETA"] if diss == 1 else 0.0
    kw.update(diss=diss, rs_eta=eta)
    limiter = (f"limiter beta = min({eta:g} max(dU, 0)/c, 1): approaching pairs only" if diss == 1 else
               "no limiter (beta = 1): approaching and separating pairs")
    b.note(f"SPH pair dissipation (SPHRUN_CONTROL_SPH DISS = {diss}): Riemann, the dissipative part of the "
           f"acoustic interface pressure along each pair, Pi_R = Zbar beta dU/(rho_i rho_j), {limiter}; it "
           "replaces the Monaghan viscosity (ALPHA/BETA, Q1/Q2 have no effect on the SPH parts); its work is "
           "booked as internal energy, half to each particle (docs/formulations.md, Riemann dissipation)")
    return diss


def _correction_bound(b: Builder, has_sph: bool, spec: forms.FormSpec | None, kw: dict) -> None:
    """SPHRUN_CONTROL_SPH BMAX: the bound of the updated-Lagrangian renormalisation (FORM 1/3/6)."""
    ext = b.deck.first("SPHRUN_CONTROL_SPH")
    bmax = ext["BMAX"] if ext is not None and ext["BMAX"] is not None else 0.0
    if bmax == 0.0:
        return
    if bmax <= 1.0:
        raise ext.error(f"BMAX = {bmax:g} would bound the correction to an empty interval", "BMAX",
                        expected="0 (unbounded) or a number > 1, e.g. 2", cls=ModelError)
    if not has_sph or spec is None or not spec.renormalise or spec.total_lagrangian:
        what = "the model has no SPH parts" if not has_sph or spec is None else (
            f"FORM {spec.form} " + ("computes its correction once, in the reference configuration"
                                    if spec.total_lagrangian else "has no renormalisation"))
        b.note(f"SPHRUN_CONTROL_SPH BMAX = {bmax:g}: no effect, {what}")
        return
    kw.update(b_max=float(bmax))
    b.note(f"SPHRUN_CONTROL_SPH BMAX = {bmax:g}: each particle's correction matrix B is blended towards I just enough "
           f"to keep its eigenvalues in [{1 / bmax:g}, {bmax:g}] (docs/formulations.md, bounded correction)")


def _hourglass_type(b: Builder, spec: forms.FormSpec | None, kw: dict) -> None:
    """SPHRUN_CONTROL_SPH HGTYP: the FORM 7/8 hourglass force of yielded pairs (1 stiffness, 2 viscous,
    3 a yielding spring; 0 the form's default, forms.HG_TYPE_DEFAULT)."""
    ext = b.deck.first("SPHRUN_CONTROL_SPH")
    typ = ext["HGTYP"] if ext is not None and ext["HGTYP"] is not None else 0
    if spec is None or not spec.total_lagrangian:
        if typ:
            b.note(f"SPHRUN_CONTROL_SPH HGTYP = {typ}: no effect, the hourglass control is FORM 7/8's")
        return
    kw.update(tl_hg_type=typ or forms.HG_TYPE_DEFAULT[spec.form])  # the run log says which (TLSPHBody)


def _viscosity(b: Builder, has_sph: bool, kw: dict, monaghan: bool = True) -> None:
    d = b.deck
    bv = d.first("CONTROL_BULK_VISCOSITY")
    q1, q2 = (bv["Q1"], bv["Q2"]) if bv is not None else (1.5, 0.06)
    kw.update(q1=q1, q2=q2)
    ext = d.first("SPHRUN_CONTROL_SPH")
    alpha = ext["ALPHA"] if ext is not None and ext["ALPHA"] is not None else q2
    beta = ext["BETA"] if ext is not None and ext["BETA"] is not None else q1
    src = "SPHRUN_CONTROL_SPH" if ext is not None and (ext["ALPHA"] is not None or ext["BETA"] is not None) \
        else "CONTROL_BULK_VISCOSITY Q2/Q1" + ("" if bv is not None else " defaults")
    if has_sph and monaghan:
        b.note(f"SPH artificial viscosity (Monaghan): alpha = {alpha:g}, beta = {beta:g} (from {src})")
    kw.update(av_alpha=alpha, av_beta=beta)
    if ext is not None:
        if ext["ASEPS"] > 0.0 and has_sph:
            b.note(f"SPH artificial stress (Monaghan 2000; Gray, Monaghan & Swift 2001): epsilon = "
                   f"{ext['ASEPS']:g}, n = {ext['ASN']:g}, W(r)/W(particle spacing) with the pair's mean h; "
                   "acts on tensile principal stresses only"
                   + ("; WARNING: epsilon above 0.5 made the tensile test case unstable (ASEPS = 1: the "
                      "energy ratio explodes); Gray et al. use 0.3" if ext["ASEPS"] > 0.5 else ""))
        if ext["XSPH"] > 0.0 and has_sph:
            b.note(f"XSPH (Monaghan 1989): particles move with v + {ext['XSPH']:g} sum_j m_j/rho_ij (v_j - v_i) "
                   "W_ij; momentum and energies use v")
        kw.update(as_eps=ext["ASEPS"], as_n=ext["ASN"], xsph=ext["XSPH"], tl_update=ext["TLUPD"],
                  tl_strain=ext["TLSTRN"])
    hg = ext["HGTL"] if ext is not None and ext["HGTL"] is not None else forms.HG_DEFAULT
    kw.update(tl_hg=hg)


def units(b) -> dict | None:
    """*CONTROL_UNITS as written (reported, never applied: sphrun.units), None without the card."""
    from ..units import describe

    e = b.deck.first("CONTROL_UNITS")
    u = None if e is None else {k: e[k] for k in ("LENGTH", "TIME", "MASS", "TEMP")}
    b.note(describe(u))
    return u
