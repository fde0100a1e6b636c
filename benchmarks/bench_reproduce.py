"""Time of the whole reproduction (``airshipsim reproduce``) once the compiled code is cached.

The first call compiles (or loads the disk cache) and reports that time separately; the target
for the full run on a 2-core machine is at most 60 s after compilation.

    python benchmarks/bench_reproduce.py [OUT_DIR]
"""

import sys
import tempfile
from pathlib import Path

from airshipsim.reproduce.main import reproduce


def main():
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="airshipsim-bench-"))
    result = reproduce(out, progress=False)
    print(f"compilation or cache load: {result['compile_s']:.1f} s")
    print(f"simulations: {result['simulate_s']:.1f} s; everything after compilation: {result['total_s']:.1f} s "
          f"(target 60 s, ratio {result['total_s'] / 60.0:.2f})")
    print(f"{result['claims_hold']} of {result['claims']} claims hold; outputs in {out}")


if __name__ == "__main__":
    main()
