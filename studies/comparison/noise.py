"""The noise section of docs/comparison.md: a Monte Carlo over seeds, per level and design."""
from __future__ import annotations

from studies.results import interval, separated
from studies.tables import num, table, window


def section(d: dict) -> str:
    """The command, the smallest level's intervals and verdict, and every level's counts."""
    return "\n\n".join([noise_head(d), table_at_base(d), noise_verdict(d), noise_levels(d)])


def noise_head(d: dict) -> str:
    return (f"White noise on the angles (rad) and on the rates (rad/s), sampled at "
            f"{d['noise_rate']:g} Hz and "
            f"held, {d['seeds']} seeds per level and design (seeds {d['noise_seed']} + i, i the "
            f"run's row); RMS of each error over {window(d['durations']['sweep'])} of the sine, "
            "mean and 95 % interval of the mean over the seeds, at the smallest level:\n\n"
            f"```sh\n{d['commands']['noise']}\n```")


def noise_verdict(d: dict) -> str:
    s = base_level(d)
    out = []
    for m, what in (("tail_rms_err_psib", "yaw"), ("tail_rms_err_thb", "pitch")):
        iv = {lb: interval(r[m]) for lb, r in s.items()}
        ranked = sorted(iv, key=lambda lb: iv[lb][0])
        pairs = [f"{a} < {b}" for a, b in zip(ranked, ranked[1:]) if separated(iv[a], iv[b])]
        out.append(f"- {what}: " + ("; ".join(pairs) + " (intervals apart); the other neighbours "
                                    "overlap" if pairs else "every pair of intervals overlaps: "
                                    "no ranking") + ".")
    return "Where the intervals of neighbours in the order of the means separate:\n\n" + "\n".join(out)


def noise_rows(d: dict) -> list[int]:
    """Rows of the noise sweep at its smallest level."""
    g = d["sweeps"]["noise"]["grid"]
    a, r = min(g["noise_angle"]), min(g["noise_rate"])
    return [i for i in range(len(g["noise_angle"])) if g["noise_angle"][i] == a and g["noise_rate"][i] == r]


def base_level(d: dict) -> dict:
    """Design -> its noise results at the smallest level."""
    rows = noise_rows(d)
    return {lb: {k: [v[i] for i in rows] for k, v in r.items()}
            for lb, r in d["sweeps"]["noise"]["designs"].items()}


def noise_levels(d: dict) -> str:
    """Runs tracked (of the seeds) at every level, per design."""
    s = d["sweeps"]["noise"]
    g = s["grid"]
    levels = list(dict.fromkeys(zip(g["noise_angle"], g["noise_rate"])))
    rows = []
    for a, b in levels:
        idx = [i for i in range(len(g["noise_angle"])) if (g["noise_angle"][i], g["noise_rate"][i]) == (a, b)]
        rows.append([f"{a:g}", f"{b:g}"] + [
            f"{sum(1 for i in idx if r['tracked'][i])} / {sum(1 for i in idx if r['lost_control'][i])}"
            for r in s["designs"].values()])
    return ("Every level: runs tracked / lost, of " + str(d["seeds"]) + " seeds:\n\n"
            + table(["angle noise", "rate noise", *s["designs"]], rows))


def table_at_base(d: dict) -> str:
    rows = []
    for lb, r in base_level(d).items():
        cells = []
        for m in ("tail_rms_err_psib", "tail_rms_err_thb"):
            mean, lo, hi = interval(r[m])
            cells.append(f"{num(mean, '.2e')} [{num(lo, '.2e')}, {num(hi, '.2e')}]")
        rows.append([lb, *cells, str(sum(1 for v in r["lost_control"] if v))])
    return table(["design", "RMS e_psib, mean [95 % interval]", "RMS e_thb, mean [95 % interval]",
                  f"lost (of {d['seeds']})"], rows)
