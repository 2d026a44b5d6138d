"""Where the bytes of a catalog.json go: bytes per key (key name included), over all entries.

Run ``python benchmarks/catalog_bytes.py catalogs/4dof/catalog.json``.  Boundary keys are
counted per inequality (``boundary.lower`` ...); a definition's name counts with its value.
"""

from __future__ import annotations

import json
import sys
from collections import Counter
from pathlib import Path


def key_bytes(path: Path) -> Counter:
    dump = lambda x: json.dumps(x, ensure_ascii=False, separators=(",", ":"))  # noqa: E731
    sizes: Counter = Counter()
    for e in json.loads(path.read_text())["entries"]:
        for key, value in e.items():
            if key == "boundary":
                for q in value:
                    for k, v in q.items():
                        sizes[f"boundary.{k}"] += len(f"{dump(k)}:{dump(v)},".encode())
            else:
                sizes[key] += len(f"{dump(key)}:{dump(value)},".encode())
    return sizes


def main() -> None:
    path = Path(sys.argv[1] if len(sys.argv) > 1 else "catalogs/4dof/catalog.json")
    sizes = key_bytes(path)
    total = path.stat().st_size
    print(f"{path}: {total:,} bytes")
    for key, size in sizes.most_common():
        print(f"  {key:32s}{size:>10,} {100 * size / total:5.1f} %")


if __name__ == "__main__":
    main()
