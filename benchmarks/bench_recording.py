"""Speed of saving and loading a 10-minute, 100 Hz recording (time + 4 channels).

Run: PYTHONPATH=src python benchmarks/bench_recording.py [folder]
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from damper_report.recording import (
    DEFAULT_CHANNELS, Recording, TripMeta, load_recording, save_recording,
)


def main(folder: Path) -> None:
    fs, n = 100.0, 60_000
    t = np.arange(n) / fs
    rng = np.random.default_rng(0)
    data = np.column_stack(
        [np.sin(2 * np.pi * (1.5 + 0.3 * j) * t) + 0.1 * rng.standard_normal(n) for j in range(4)]
    )
    rec = Recording(tuple(c.name for c in DEFAULT_CHANNELS),
                    tuple(c.role for c in DEFAULT_CHANNELS), data, fs, TripMeta(vehicle="bench"))
    for suffix, digits in ((".xlsx", 10), (".csv", 10), (".csv", 7)):
        path = folder / f"bench{digits}{suffix}"
        start = time.perf_counter()
        save_recording(rec, path, digits=digits)
        saved = time.perf_counter()
        loaded = load_recording(path)
        loaded_at = time.perf_counter()
        error = np.max(np.abs(loaded.data - data) / np.abs(data))
        print(f"{path.name:16s} save {saved - start:5.2f} s  load {loaded_at - saved:5.2f} s  "
              f"{path.stat().st_size / 1e6:5.2f} MB  max rel. error {error:.1e}")


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tmp))
