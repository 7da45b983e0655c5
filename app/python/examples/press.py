# Integral and proportional force control on the default press, from Python: README "From
# Python" shows this file; scripts/figures.sh runs it to make docs/python_press.png.
#   PYTHONPATH=build/python /usr/bin/python3 app/python/examples/press.py [FIGURE.png]
import sys

import matplotlib

matplotlib.use("Agg")  # a file, no window (leave this out in a notebook)
import matplotlib.pyplot as plt
import pandas

import forcelab

runs = {law: forcelab.run("default.yaml", set={"controller.type": law})
        for law in ("integral", "proportional")}

fig, ax = plt.subplots(figsize=(8, 3.6))
for law, run in runs.items():
    ax.plot(run.log["t"], run.log["TrueForc[2]"], label=f"TrueForc z, {law}")
ref = runs["integral"].log  # the same script commands the same force to both
ax.plot(ref["t"], ref["RefForc[2]"], "k--", lw=0.8, label="RefForc z")
ax.set(xlabel="t (s)", ylabel="N", title="The default press (assets/scenarios/default.yaml)")
ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "press.png", dpi=100)

print(pandas.DataFrame({law: run.metrics["z"] for law, run in runs.items()}).round(3))
