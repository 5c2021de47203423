# %% [markdown]
# # Sink speed against yield stress, from Python
#
# A notebook-style script (each `# %%` a cell): load the reference gear, sweep sink speed and
# the valve's yield stress, and plot the strut's efficiency and the load factor over the
# grid, with the landings where the strut bottoms marked. It runs as a test of the package
# (`crates/touchdown-py/tests/test_example.py`); run it yourself with
# `python docs/python/sweep_example.py [OUT_DIR]`.

# %%
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display needed; drop this line in a notebook
import matplotlib.pyplot as plt

import touchdown

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
repo = Path(__file__).resolve().parents[2]

# %% The gear: the reference scenario at 50 kPa, one landing first.
gear = touchdown.Scenario.load(str(repo / "scenarios" / "reference-50kpa.toml"))
one = touchdown.run(gear)
print(f"one landing: stroke {one.metrics['stroke_max']:.3f} m, n = {one.metrics['ground_load_factor']:.2f}")

# %% The study: 25 sink speeds by 21 yield stresses, as a dict of a study file's keys.
study = {
    "scenario": str(repo / "scenarios" / "reference-50kpa.toml"),
    "sampling": "grid",
    "axis": [
        {"key": "aircraft.sink_speed", "start": 1.0, "stop": 4.0, "count": 25},
        {"key": "control.yield_stress", "start": 0.0, "stop": 60e3, "count": 21},
    ],
}
frame = touchdown.sweep(study)
print(f"{len(frame)} landings, {int(frame['bottomed'].sum())} bottomed, "
      f"{int((frame['status'] != 'ok').sum())} failed")

# %% Efficiency and load factor over the grid.
fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
for ax, metric, label in [
    (axes[0], "efficiency", "strut efficiency [-]"),
    (axes[1], "ground_load_factor", "load factor [-]"),
]:
    grid = frame.pivot(index="control.yield_stress", columns="aircraft.sink_speed", values=metric)
    mesh = ax.pcolormesh(grid.columns, grid.index / 1e3, grid.to_numpy(), shading="nearest")
    fig.colorbar(mesh, ax=ax, label=label)
    bottomed = frame[frame["bottomed"].fillna(False).astype(bool)]
    ax.scatter(bottomed["aircraft.sink_speed"], bottomed["control.yield_stress"] / 1e3,
               marker="x", color="white", s=12, label="bottomed")
    ax.set_xlabel("sink speed [m/s]")
    ax.set_ylabel("yield stress [kPa]")
    ax.set_title(label.split(" [")[0])
    if len(bottomed):
        ax.legend(loc="upper left")
fig.savefig(out / "sweep_example.png", dpi=120)
print(f"wrote {out / 'sweep_example.png'}")

# %% The best yield stress for each sink speed, by efficiency, among landings that do not bottom.
ok = frame[~frame["bottomed"].fillna(True).astype(bool)]
best = ok.loc[ok.groupby("aircraft.sink_speed")["efficiency"].idxmax()]
print(best[["aircraft.sink_speed", "control.yield_stress", "efficiency", "ground_load_factor"]]
      .to_string(index=False))
