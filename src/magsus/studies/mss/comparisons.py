"""Tables 10.3-10.5 of Meeker (1996) beside our currents: the comparisons and tables of the
stereotaxis section (no, limited and unlimited skid).
"""

from __future__ import annotations

import numpy as np

MODES = ("none", "limited", "unlimited")
MODE_LABEL = {"none": "no skid", "limited": "limited skid (20 deg)", "unlimited": "unlimited skid"}


def _comparisons(data: dict) -> list:
    """Tables 10.3-10.5: every published current, alpha, cost and skid angle."""
    return (
        _no_skid_comparisons(data)
        + _limited_skid_comparisons(data)
        + _unlimited_skid_comparisons(data)
    )


def _no_skid_comparisons(data: dict) -> list:
    """Table 10.3: no-skid currents and alpha."""
    from magsus.report import Comparison

    out = []
    order = data["coil_order"]
    for r in data["tables"]["10.3"]:
        ex = r["example"]
        if r["published"] is not None:
            for j, c in enumerate(order):
                pub = float(r["published"][j])
                ours = float(r["ours"][j])
                ok = abs(ours / pub - 1) <= 0.03
                note = ""
                if ex == "1.1" and c == "-Y":
                    note = (
                        "G nearly singular (sigma ratio 6.5e-3): rounding of the printed "
                        "point alone moves this current by up to 8 %; within 3 % of the "
                        "largest current of the row"
                    )
                out.append(
                    Comparison(
                        f"Table 10.3 ex {ex}, {c} current", ours, pub, "3 %", ok, "A/N", note
                    )
                )
        a, ap = float(r["alpha"]), float(r["alpha_published"])
        out.append(
            Comparison(
                f"Table 10.3 ex {ex}, alpha"
                + (" (eq 10.15, no aligned solution)" if ex == "1.6" else ""),
                a,
                ap,
                "max(0.1, 2 %)",
                abs(a - ap) <= max(0.1, 0.02 * abs(ap)),
                "T/N",
                "status " + r["status"],
            )
        )
    return out


def _limited_skid_comparisons(data: dict) -> list:
    """Table 10.4: limited-skid cost i'i (ours at most the published + 1 %)."""
    from magsus.report import Comparison

    out = []
    for r in data["tables"]["10.4"]:
        ex = r["example"]
        out.append(
            Comparison(
                f"Table 10.4 ex {ex}, i'i (ours at most published + 1 %)",
                float(r["cost"]),
                float(r["cost_published"]),
                "<= +1 %",
                r["cost"] <= 1.01 * r["cost_published"],
                "(A/N)^2",
                f"ours {r['cheaper_by_pct']:.1f} % cheaper; skid {r['skid_deg']:.2f} deg"
                f" (published {r['skid_published']}); alpha {r['alpha']:.3g} T/N "
                f"(published {r['alpha_published']}); "
                + (
                    "the published currents, evaluated in our model on the seed aligned with "
                    f"their field, give the 1 N force to within {r['published_force_error']:.3f} N"
                    if r["alpha_published"] > 0
                    else "published alpha = 0: their field at the seed vanishes, so the seed "
                    "orientation, hence the force, of the published currents cannot be checked"
                ),
            )
        )
    return out


def _unlimited_skid_comparisons(data: dict) -> list:
    """Table 10.5: unlimited-skid currents (sign of the vector matched), alpha, skid angle."""
    from magsus.report import Comparison

    out = []
    order = data["coil_order"]
    for r in data["tables"]["10.5"]:
        ex = r["example"]
        pubv = np.array(r["published"], float)
        if ex == "3.2":
            pubv[5] = 290.0
        scale = np.max(np.abs(pubv))
        for j, c in enumerate(order):
            pub = float(pubv[j])
            ours = float(r["ours"][j])
            ok = abs(ours - pub) <= 0.02 * abs(pub) if pub != 0 else abs(ours) <= 0.02 * scale
            note = (
                "printed 2290: print error, physics gives ~290" if (ex == "3.2" and j == 5) else ""
            )
            if not ok and abs(ours - pub) <= 0.02 * scale:
                note = "small entry: within 2 % of the largest current of the row"
            out.append(
                Comparison(
                    f"Table 10.5 ex {ex}, {c} current (sign of vector matched)",
                    ours,
                    pub,
                    "2 %",
                    ok,
                    "A/N",
                    note,
                )
            )
        a, ap = float(r["alpha"]), float(r["alpha_published"])
        out.append(
            Comparison(f"Table 10.5 ex {ex}, alpha", a, ap, "1 %", abs(a / ap - 1) <= 0.01, "T/N")
        )
        s_, sp = float(r["skid_deg"]), float(r["skid_published"])
        out.append(
            Comparison(
                f"Table 10.5 ex {ex}, skid angle",
                s_,
                sp,
                "0.5 deg",
                abs(s_ - sp) <= 0.5,
                "deg",
                f"{r['n_minima']} distinct local minima (up to sign)",
            )
        )
    return out


def _tables(data: dict) -> list:
    """Tables 10.3-10.5, ours beside the published rows."""
    return [_table_10_3(data), _table_10_4(data), _table_10_5(data)]


def _table_10_3(data: dict):
    """Table 10.3: no-skid currents and alpha, ours and published."""
    from magsus.report import Table

    rows = []
    for r in data["tables"]["10.3"]:
        o = ["-" if not np.isfinite(x) else round(float(x)) for x in r["ours"]]
        p = r["published"] or ["-"] * 6
        rows.append((r["example"], "ours", *o, round(float(r["alpha"]), 3), r["status"]))
        rows.append(("", "published", *p, r["alpha_published"], ""))
    return Table(
        "Table 10.3: no-skid currents, A/N",
        ("#", "", *data["coil_order"], "alpha T/N", "status"),
        tuple(rows),
    )


def _table_10_4(data: dict):
    """Table 10.4: limited-skid currents, alpha, skid angle and cost, ours and published."""
    from magsus.report import Table

    rows = []
    for r in data["tables"]["10.4"]:
        rows.append(
            (
                r["example"],
                "ours",
                *[round(float(x)) for x in r["ours"]],
                round(float(r["alpha"]), 3),
                round(float(r["skid_deg"]), 2),
                f"{r['cost']:.4g}",
                r["status"],
            )
        )
        rows.append(
            (
                "",
                "published",
                *[int(x) for x in r["published"]],
                r["alpha_published"],
                r["skid_published"],
                f"{r['cost_published']:.4g}",
                f"ours {r['cheaper_by_pct']:.1f} % cheaper",
            )
        )
    return Table(
        "Table 10.4: limited-skid (20 deg) currents, A/N",
        ("#", "", *data["coil_order"], "alpha T/N", "skid deg", "i'i", "note"),
        tuple(rows),
        note="Ours: grid of 0.5 deg over the whole cone refined by SLSQP from the "
        "4 best separated grid minima; the dissertation searched a coarser grid.",
    )


def _table_10_5(data: dict):
    """Table 10.5: unlimited-skid currents, alpha and skid angle, ours and published."""
    from magsus.report import Table

    rows = []
    for r in data["tables"]["10.5"]:
        rows.append(
            (
                r["example"],
                "ours",
                *[round(float(x)) for x in r["ours"]],
                round(float(r["alpha"]), 3),
                round(float(r["skid_deg"]), 2),
                r["n_minima"],
            )
        )
        rows.append(
            (
                "",
                "published",
                *[int(x) for x in r["published"]],
                r["alpha_published"],
                r["skid_published"],
                "",
            )
        )
    return Table(
        "Table 10.5: unlimited-skid currents, A/N (sign of the whole vector "
        "matched to the published one)",
        ("#", "", *data["coil_order"], "alpha T/N", "skid deg", "distinct minima"),
        tuple(rows),
        note="Row 3.2 +Z is printed 2290; the physics gives ~290.",
    )
