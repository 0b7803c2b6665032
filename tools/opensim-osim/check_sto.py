#!/usr/bin/env python3
"""Read hillsim's .sto output back with OpenSim 4.6's TimeSeriesTable and Storage.

    /tmp/osim2/bin/python tools/opensim-osim/check_sto.py [path/to/hillsim]

Runs `hillsim scenario --osim tests/data/osim/Rajagopal2015.osim --muscle soleus_r` through
`hillsim run --format sto` and `--format csv`, reads the .sto with opensim.TimeSeriesTable (and
opensim.Storage), and checks: the row and column counts, the header's metadata (inDegrees, the
unit lines), the column labels (OpenSim's output names), and every number against the CSV (with
OpenSim's sign for fiber_velocity). Prints what it checked; exits non-zero on a mismatch.
"""

import csv
import io
import subprocess
import sys
import tempfile
from pathlib import Path

import opensim as osim

ROOT = Path(__file__).resolve().parents[2]
EXE = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "target" / "release" / "hillsim")
RENAMED = {"muscle_force": ("fiber_force", 1), "muscle_length": ("fiber_length", 1), "muscle_velocity": ("fiber_velocity", -1),
           "norm_muscle_length": ("normalized_fiber_length", 1)}


def main():
    scenario = subprocess.run([EXE, "scenario", "--osim", str(ROOT / "tests/data/osim/Rajagopal2015.osim"), "--muscle", "soleus_r",
                               "millard-suspended", "--set", "mass=300", "--set", "t_end=0.1"], check=True, capture_output=True, text=True).stdout
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scenario.json"
        path.write_text(scenario)
        sto = subprocess.run([EXE, "run", str(path), "--format", "sto"], check=True, capture_output=True, text=True).stdout
        table_csv = subprocess.run([EXE, "run", str(path), "--format", "csv"], check=True, capture_output=True, text=True).stdout
        sto_path = Path(tmp) / "run.sto"
        sto_path.write_text(sto)
        table = osim.TimeSeriesTable(str(sto_path))
        storage = osim.Storage(str(sto_path))
    rows = list(csv.DictReader(io.StringIO(table_csv)))
    labels = list(table.getColumnLabels())
    assert table.getNumRows() == len(rows) == storage.getSize(), (table.getNumRows(), len(rows), storage.getSize())
    assert table.getTableMetaDataString("inDegrees") == "no"
    assert table.getTableMetaDataString("units.tendon_force") == "N"
    times = table.getIndependentColumn()
    worst = 0.0
    for name in rows[0]:
        if name == "time":
            for i, r in enumerate(rows):
                assert times[i] == float(r["time"]), (i, times[i], r["time"])
            continue
        label, sign = RENAMED.get(name, (name, 1))
        assert label in labels, (label, labels)
        column = table.getDependentColumn(label)
        for i, r in enumerate(rows):
            ours = sign * float(r[name])
            worst = max(worst, abs(column[i] - ours))
            assert column[i] == ours, (label, i, column[i], ours)
    print(f"{osim.GetVersionAndDate()}: TimeSeriesTable read {table.getNumRows()} rows x {table.getNumColumns()} columns "
          f"(Storage {storage.getSize()} rows); metadata inDegrees=no, units.*; every number equal to hillsim's CSV (max |diff| {worst})")


if __name__ == "__main__":
    main()
