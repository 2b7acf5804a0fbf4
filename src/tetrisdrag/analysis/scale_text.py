"""The scale study's results page: Markdown generated from its section.

Every sentence states what the numbers of the section say, with the rule
it applies and the interval's type and level as the section records them.
"""

from __future__ import annotations

import numpy as np


def _ok(x) -> bool:
    """A number, not NaN (``analysis.json`` writes NaN as null)."""
    return x is not None and bool(np.isfinite(x))


def _f(x, nd=3) -> str:
    return f"{x:.{nd}g}" if _ok(x) else "n/a"


def _ci(lo, hi, nd=3) -> str:
    return f"[{_f(lo, nd)}, {_f(hi, nd)}]"


def _status(sec) -> list:
    L = ["| sweep | W | H0 | D | runs found | of | complete |", "|---|---|---|---|---|---|---|"]
    L += [f"| {r['sweep']} | {r['W']} | {r['H0']} | {r['D']} | {r['found']} | {r['expected']} | "
          f"{'yes' if r['complete'] else '**no**'} |" for r in sec.inventory]
    return L


def _rules(sec) -> str:
    pct = f"{100 * sec.level:g} %"
    return (f"Intervals: {sec.interval} bootstrap over runs ({sec.n_boot} resamples, "
            f"each ensemble resampled on its own), {pct}. Two consecutive sizes or starts "
            f"*agree* where the {pct} interval of their mean relative difference d holds 0 "
            f"or |d| <= {sec.agree_rel:g}; they *converge* where |d| of the last pair is "
            f"below that of the first; a width check is *flagged* at a depth where the "
            f"interval of F(2W)/F(W) - 1 excludes 0 and |F(2W)/F(W) - 1| > "
            f"{sec.agree_rel:g}.")


def _with_results(L, part: dict, missing):
    """The entries of ``part`` that hold results, in order; for each other one the lines
    ``missing(key)`` go to ``L`` in its place."""
    for key, value in part.items():
        if value:
            yield key, value
        else:
            L += missing(key)


def _fss(sec) -> list:
    L = ["## Finite-size scaling", ""]
    for c, f in _with_results(L, sec.fss, lambda c: [
            f"- H0 = {c} D: fewer than two sizes finished; nothing to fit.", ""]):
        L.append(f"**H0 = {c} D**, sizes {', '.join(map(str, f['sizes']))} "
                 f"(runs {', '.join(f'{D}: {n}' for D, n in f['n_runs'].items())}).")
        fit = f["fit"]
        if fit:
            bound = " (at the end of its range: the data do not fix it)" if fit["at_bound"] \
                else ""
            p = fit.get("p_value")
            verdict = "" if p is None else (
                f" (p {_f(p)}: " + ("the form describes the sizes)" if p >= 1 - sec.level
                                    else "rejected: the form does not describe the sizes)"))
            L.append(f"One-omega fit F/D^2 = y(z/D)(1 + b D^-omega): omega = "
                     f"{_f(fit['omega'])} {_ci(*fit['omega_ci'])}{bound}, chi^2/dof = "
                     f"{_f(fit['chi2_per_dof'])}{verdict}.")
        tab = f["a_table"]
        if tab["z_D"]:
            L += ["", "| sizes | " + " | ".join(f"a at z/D = {x:g}" for x in tab["z_D"]) + " |",
                  "|---|" + "---|" * len(tab["z_D"])]
            for i, (D1, D2) in enumerate(zip(f["sizes"], f["sizes"][1:])):
                L.append(f"| {D1} -> {D2} | " + " | ".join(
                    f"{_f(tab['a'][i][j])} {_ci(tab['a_ci'][0][i][j], tab['a_ci'][1][i][j])}"
                    for j in range(len(tab["z_D"]))) + " |")
        pairs, verdict, since = _convergence(f, f["sizes"], "", "D", "the largest sizes")
        L += ["", f"Consecutive sizes (d = mean over z/D of F/D^2 ratio - 1): {pairs}. "
                  f"**{verdict}**{since}.", ""]
    return L


def _convergence(part, keys, prefix, name, last) -> tuple:
    """The text of consecutive designs' agreement: the pairs, the verdict, since where."""
    pairs = "; ".join(
        f"{prefix}{a} -> {b}: d = {_f(d)} {_ci(lo, hi)}{' (agree)' if ok else ''}"
        for a, b, d, lo, hi, ok in zip(keys, keys[1:], part["d"], part["d_ci"][0],
                                       part["d_ci"][1], part["agree"]))
    verdict = {True: "converging", False: "not converging", None: "one pair: no trend"}[
        part["converging"]]
    since = (f"; every pair agrees from {name} = {part['converged_from']}"
             if part["converged_from"] else f"; {last} do not agree yet")
    return pairs, verdict, since


def _history(sec) -> list:
    L = ["## Start depth", ""]
    for D, h in _with_results(L, sec.history,
                              lambda D: [f"- D = {D}: fewer than two starts finished.", ""]):
        pairs, verdict, since = _convergence(h, h["starts"], "H0 ", "H0", "the deepest starts")
        lam = ", ".join(f"{u:g}: {_f(v)} {_ci(lo, hi)}" for u, v, lo, hi in zip(
            h["u"], h["lambda_u"], h["lambda_u_ci"][0], h["lambda_u_ci"][1]))
        L += [f"**D = {D}**, starts H0 = {', '.join(map(str, h['starts']))}. F(z; z0) at the "
              f"depths every start reaches ({', '.join(f'{z:g}' for z in h['common_depths'])}): "
              f"{pairs}. **{verdict}**{since}.",
              f"lambda from F = z^lambda g(z/z0) (slope of ln F across starts at fixed u = "
              f"z/z0): pooled {_f(h['lambda_pooled'])} {_ci(*h['lambda_pooled_ci'])}; per u "
              f"{lam}.", "",
              "| H0 | " + " | ".join(f"lambda_eff at z/z0 = {u:g}" for u in h["u"]) + " |",
              "|---|" + "---|" * len(h["u"])]
        for k, H0 in enumerate(h["starts"]):
            L.append(f"| {H0} | " + " | ".join(
                f"{_f(h['lambda_eff'][k][j])} "
                f"{_ci(h['lambda_eff_ci'][0][k][j], h['lambda_eff_ci'][1][k][j])}"
                for j in range(len(h["u"]))) + " |")
        L.append("")
    return L


def _width(sec) -> list:
    L = ["## Width check", ""]
    if not sec.width:
        L.append("- No design has finished runs at twice its width yet.")
    for name, w in _with_results(L, sec.width, lambda name: [
            f"- {name}: too few runs at one of the two widths."]):
        vals = "; ".join(f"z = {z:g}: {_f(r)} {_ci(lo, hi)}{' **flagged**' if fl else ''}"
                         for z, r, lo, hi, fl in zip(w["depths"], w["ratio"], w["ratio_ci"][0],
                                                     w["ratio_ci"][1], w["flagged"]))
        L.append(f"- {name} (W = {w['W']} vs {2 * w['W']}, H0 = {w['H0']}, D = {w['D']}): "
                 f"F(2W)/F(W) - 1 at {vals}. "
                 f"{'**Flagged**' if w['any_flagged'] else 'Unchanged within the intervals'}.")
    return L + [""]


def _column(sec) -> list:
    L = ["## The column above the object", ""]
    for D, c in _with_results(L, sec.column,
                              lambda D: [f"- D = {D}: no start with the column recorded."]):
        L += [f"**D = {D}**: per start and depth, packing fraction phi of the column above "
              f"the object, heave (rows), and the correlation over runs of F with the heave "
              f"and with phi.", "",
              "| H0 | z | F | phi | heave | r(F, heave) | r(F, phi) |",
              "|---|---|---|---|---|---|---|"]
        for k, H0 in enumerate(c["starts"]):
            for j, z in enumerate(c["depths"]):
                if not _ok(c["F"][k][j]):
                    continue
                L.append(f"| {H0} | {z:g} | {_f(c['F'][k][j], 4)} | {_f(c['phi'][k][j], 4)} | "
                         f"{_f(c['heave'][k][j])} | {_f(c['r_heave'][k][j], 2)} "
                         f"{_ci(c['r_heave_ci'][0][k][j], c['r_heave_ci'][1][k][j], 2)} | "
                         f"{_f(c['r_phi'][k][j], 2)} "
                         f"{_ci(c['r_phi_ci'][0][k][j], c['r_phi_ci'][1][k][j], 2)} |")
        L += [""] + _column_per_start(c)
    return L


def _column_per_start(c) -> list:
    """Per start: the undisturbed column's packing, and where the object leaves the bed."""
    if "breakout" not in c:
        return []
    L = ["Per start: phi at the first step (the settled bed above the object, against which "
         "the processed column above is looser or denser), the breakout (the depth z of the "
         "last step that lifted anything: positive where the surface above the object has "
         "sunk and the object comes out below the initial surface) and the fraction of runs "
         "whose breakout is below the initial surface.", "",
         "| H0 | phi at the first step | breakout z (rows) | runs out below the surface |",
         "|---|---|---|---|"]
    for k, H0 in enumerate(c["starts"]):
        cell = [f"{_f(c[n][k], d)} {_ci(c[n + '_ci'][0][k], c[n + '_ci'][1][k], d)}"
                for n, d in (("phi_start", 4), ("breakout", 3), ("below_surface", 2))]
        L.append(f"| {H0} | " + " | ".join(cell) + " |")
    return L + [""]


def partial_note(missing, n_sweeps: int) -> str:
    """The line that opens a partial summary: how many of the ``n_sweeps`` are not complete,
    and which."""
    verb = "is" if len(missing) == 1 else "are"
    return (f"**Partial**: {len(missing)} of {n_sweeps} sweeps {verb} not complete "
            f"({', '.join(missing)}); what follows uses the finished runs only.")


def scale_summary(sec) -> str:
    """The Markdown of the scale study's results (partial where designs are missing)."""
    if not sec:
        return "No run of the scale study's designs was found."
    L = []
    if sec.missing:
        L += [partial_note(sec.missing, len(sec.inventory)), ""]
    L += [_rules(sec), ""]
    L += _fss(sec) + _history(sec) + _width(sec) + _column(sec)
    L += ["## Sweeps", ""] + _status(sec)
    return "\n".join(L)

