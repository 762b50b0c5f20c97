"""Peak memory (RSS) of reading a 3-hour, 6-channel, 1-kHz CSV recording.

The file (time + 6 channels, 10.8 million rows) is written once into the folder given (or a
temporary one); each measurement runs ``load_recording`` in a fresh process and reports its
peak RSS against the decoded float32 signal array (target: at most twice that array).

Run (Linux): PYTHONPATH=src python benchmarks/bench_memory.py [folder]
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HOURS, CHANNELS, FS_HZ = 3.0, 6, 1000.0
ROWS = int(HOURS * 3600 * FS_HZ)
_CHUNK = 1_000_000

_MEASURE = """
import json, sys, time
from damper_report.recording import LoadSettings, load_recording

def peak_mb():  # VmHWM: the peak of this program (ru_maxrss would count the parent's, forked)
    line = next(l for l in open("/proc/self/status") if l.startswith("VmHWM"))
    return int(line.split()[1]) / 1024

base = peak_mb()
start = time.perf_counter()
rec = load_recording(sys.argv[1], LoadSettings(all_channels=True))
elapsed = time.perf_counter() - start
print(json.dumps({"rss_mb": peak_mb(), "imports_mb": base, "seconds": elapsed,
                  "array_mb": rec.data.nbytes / 2**20, "shape": list(rec.data.shape),
                  "dtype": str(rec.data.dtype)}))
"""


def write_csv(path: Path) -> None:
    """Time (s) and six channels of band-limited noise (m/s², 7 significant digits)."""
    rng = np.random.default_rng(0)
    with path.open("w", encoding="utf-8") as f:
        f.write("# vehicle: bench\n# car: 1\ntime," + ",".join(f"ch{j}" for j in range(CHANNELS)) + "\n")
        for lo in range(0, ROWS, _CHUNK):
            n = min(_CHUNK, ROWS - lo)
            block = np.column_stack([np.arange(lo, lo + n) / FS_HZ,
                                     0.3 * rng.standard_normal((n, CHANNELS))])
            np.savetxt(f, block, fmt=["%.3f"] + ["%.7g"] * CHANNELS, delimiter=",")


def measure(path: Path) -> dict:
    proc = subprocess.run([sys.executable, "-c", _MEASURE, str(path)], capture_output=True,
                          text=True, check=True)
    return json.loads(proc.stdout)


def main(folder: Path) -> None:
    path = folder / "3h-6ch-1khz.csv"
    if not path.exists():
        write_csv(path)
    result = measure(path)
    ratio = result["rss_mb"] / result["array_mb"]
    print(f"{path.name}: {path.stat().st_size / 1e6:.0f} MB, {result['shape'][0]} rows × "
          f"{result['shape'][1]} channels ({result['dtype']})")
    print(f"read in {result['seconds']:.1f} s; peak RSS {result['rss_mb']:.0f} MB "
          f"(imports {result['imports_mb']:.0f} MB) = {ratio:.2f} × the decoded array "
          f"({result['array_mb']:.0f} MB); target ≤ 2")


if __name__ == "__main__":
    if len(sys.argv) > 1:
        main(Path(sys.argv[1]))
    else:
        with tempfile.TemporaryDirectory() as tmp:
            main(Path(tmp))
