"""Table 4 (section 4.3.1): trim at mu = 0.05 for the four inflow models (deg)."""

from __future__ import annotations

import math

from ..physics.inflow.registry import PAPER_MODELS
from .report import markdown_table, signed, write_csv, write_text
from .runner import Context, trim


def study_table4(ctx: Context, paper: dict) -> dict:
    """Trim at mu = 0.05 for the four inflow models (section 4.3.1, Table 4)."""
    study = "table4"
    table = paper["table4"]
    names = table["rows"]
    models, csv_rows, worst = {}, [], 0.0
    for inflow in PAPER_MODELS:
        op = trim(ctx, study, inflow, table["mu"])
        ours = (None if op is None else
                [math.degrees(v) for v in (*op.controls, op.theta, op.phi)])
        rows = {}
        for k, name in enumerate(names):
            o, p = (None if ours is None else ours[k]), table[inflow][k]
            d = None if o is None else o - p
            rows[name] = {"ours_deg": o, "paper_deg": p, "diff_deg": d}
            csv_rows.append([inflow, name, o, p, d])
            worst = max(worst, abs(d)) if d is not None else worst
        models[inflow] = rows
    write_csv(ctx, "table4.csv", ["inflow", "variable", "ours_deg", "paper_deg", "diff_deg"],
              csv_rows)
    header = ["variable"] + [f"{m} {s}" for m in PAPER_MODELS
                             for s in ("ours", "paper", "Δ")]

    def cell(v):
        return "failed" if v is None else f"{v:.3f}"

    md_rows = [[name] + [cell(models[m][name][key]) for m in PAPER_MODELS
                         for key in ("ours_deg", "paper_deg", "diff_deg")] for name in names]
    write_text(ctx, "table4.md",
               f"# Table 4: trim angles (deg) at mu = {table['mu']} for the four inflow "
               "models\n\n" + markdown_table(header, md_rows))
    return {"mu": table["mu"], "models": models, "max_abs_diff_deg": worst}


#: how docs/validation.md names the inflow models
DOC_NAMES = {"uniform": "uniform", "drees": "Drees", "updated_drees": "updated Drees",
             "dynamic": "dynamic"}
DOC_SYMBOLS = {"theta_0": "θ0", "theta_1c": "θ1c", "theta_1s": "θ1s", "theta_tr": "θtr",
               "theta": "Θ", "phi": "Φ"}


def model_minus_paper_markdown(table4: dict, agreement_deg: float) -> str:
    """docs/validation.md's Table 4 (model − paper, deg), from this study's summary: an
    entry within agreement_deg is marked ✓."""
    names = list(next(iter(table4["models"].values())))

    def cell(d):
        if d is None:
            return "failed"
        return signed(d) + (" ✓" if abs(d) <= agreement_deg else "")

    rows = [[DOC_NAMES[m]] + [cell(table4["models"][m][n]["diff_deg"]) for n in names]
            for m in PAPER_MODELS]
    return markdown_table(["inflow"] + [DOC_SYMBOLS[n] for n in names], rows)
