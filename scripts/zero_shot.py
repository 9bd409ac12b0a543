#!/usr/bin/env python3
"""Zero-shot check of a graph-policy run on held-out generated products.

    python3 scripts/zero_shot.py RUN [--rarl build/release/src/cli/rarl] [--sizes 10 15 20 30 40 50]
                                     [--per-size 2] [--seed 1000] [--max-states 2000000]

For each size, --per-size products are generated (`rarl assembly generate`, seeds from --seed on,
so none is a product the run trained on) with the human budget and rules of the run's own task,
then `rarl eval RUN --task P --greedy --certify --json` plays and certifies the run's robot on
each. Prints one row per product and the summary the README quotes: how often the learned robot
is at most the best rule's makespan with the cooperative human, how often its worst case is at
most the best rule's, and within 5% of T_rob where T_rob is exact.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()}")
    return p.stdout


def task_settings(run_dir):
    """The human budget and rules of the run's own task (task.yaml), as generate options."""
    text = open(os.path.join(run_dir, "task.yaml")).read()
    opts, section = {}, None
    for line in text.splitlines():
        if not line.startswith(" ") and line.endswith(":"):
            section = line[:-1]
            continue
        key, _, value = line.strip().partition(":")
        value = value.split("#")[0].strip()
        if section == "human" and key in ("mistakes", "delay"):
            opts["--" + key] = value
        if section == "rules" and key == "turns":
            opts["--turns"] = value
    return [x for kv in opts.items() for x in kv]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run")
    ap.add_argument("--rarl", default="build/release/src/cli/rarl")
    ap.add_argument("--sizes", type=int, nargs="+", default=[10, 15, 20, 30, 40, 50])
    ap.add_argument("--per-size", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--order-strength", type=float, default=0.4)
    ap.add_argument("--max-states", type=int, default=2000000)
    ap.add_argument("--threads", type=int, default=1, help="rarl eval --threads: the certificates' network on this many threads")
    a = ap.parse_args()
    settings = task_settings(a.run)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in a.sizes:
            for k in range(a.per_size):
                seed = a.seed + 100 * n + k
                path = os.path.join(tmp, f"gen{n}-{seed}.yaml")
                run([a.rarl, "assembly", "generate", "--ops", str(n), "--order-strength", str(a.order_strength),
                     "--seed", str(seed), "--out", path] + settings)
                j = json.loads(run([a.rarl, "eval", a.run, "--task", path, "--greedy", "--certify", "--json",
                                    "--max-states", str(a.max_states)] + (["--threads", str(a.threads)] if a.threads > 1 else [])))
                base = j["baselines"]
                best_coop = min(b["nominal"] for b in base.values())
                best_worst = min(b.get("worst_at_most") or b.get("worst") or 10**9 for b in base.values())
                learned = j["learned"]
                worst = learned.get("worst") if learned.get("worst_exact") else None
                at_most = learned.get("worst_at_most")
                rows.append({"ops": n, "seed": seed, "t_nom": j["nominal"], "nom_exact": j["bounds"]["nominal"]["exact"],
                             "t_rob": j["robust"] if j["exact"] else None, "coop": learned["nominal"],
                             "rule_coop": best_coop, "worst": worst, "at_most": at_most, "unbounded": learned.get("worst_unbounded", False),
                             "rule_worst": best_worst})
                r = rows[-1]
                if r["worst"]:
                    worst_text = str(r["worst"])
                elif r["unbounded"]:
                    worst_text = "unbounded"
                else:
                    worst_text = f"<= {at_most} (bound)" if at_most else "past the limit"
                print(f"{n:4d} ops seed {seed}: T_nom {r['t_nom']}{'' if r['nom_exact'] else ' (bound)'}"
                      f"  T_rob {r['t_rob'] if r['t_rob'] else '-'}  learned {r['coop']} / {worst_text}"
                      f"  best rule {r['rule_coop']} / {r['rule_worst']}", flush=True)
    total = len(rows)
    coop_ok = sum(r["coop"] <= r["rule_coop"] for r in rows)
    near_nom = sum(r["nom_exact"] and r["coop"] <= 1.02 * r["t_nom"] for r in rows)
    with_worst = [r for r in rows if r["worst"] is not None]
    worst_ok = sum(r["worst"] <= r["rule_worst"] for r in with_worst)
    with_rob = [r for r in with_worst if r["t_rob"]]
    near_rob = sum(r["worst"] <= 1.05 * r["t_rob"] for r in with_rob)
    print(f"\n{total} held-out products: cooperative human, learned <= best rule on {coop_ok}/{total}, "
          f"within 2% of T_nom on {near_nom}/{total}; worst case (exact on {len(with_worst)}): "
          f"<= best rule's on {worst_ok}/{len(with_worst)}, within 5% of T_rob on {near_rob}/{len(with_rob)}; "
          f"unbounded {sum(r['unbounded'] for r in rows)}")


if __name__ == "__main__":
    main()
