"""A result folder of `touchdown run` read as a script reads it: history.csv with pandas'
read_csv and no option, its columns as summary.json describes them, its event column naming
the events of summary.json one to one, and no row repeated.

Usage: python3 tests/python/read_history.py RESULT_DIR
"""

import json
import sys
from pathlib import Path

import pandas


def main(folder: Path) -> None:
    summary = json.loads((folder / "summary.json").read_text())
    history = pandas.read_csv(folder / "history.csv")
    names = [c["name"] for c in summary["columns"]]
    assert list(history.columns) == names, (list(history.columns), names)
    for column in names[:16]:
        assert history[column].dtype == "float64", (column, history[column].dtype)
    events = history["event"].dropna().tolist()
    kinds = [e["kind"] for e in summary["events"]]
    assert events == kinds, (events, kinds)
    repeated = history.duplicated().sum()
    assert repeated == 0, f"{repeated} repeated rows"
    peak = summary["strut_force_peak"]
    assert peak >= history["strut_force"].max(), (peak, history["strut_force"].max())
    print(f"read_history: {len(history)} rows, {len(events)} events, {len(names)} columns: ok")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
