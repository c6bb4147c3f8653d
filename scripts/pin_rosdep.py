"""Pin the rosdistro entries package.xml's dependencies resolve through (test/data/rosdep/).

rosdep resolves a system dependency through rosdistro's ``rosdep/base.yaml`` and
``rosdep/python.yaml`` and a ROS package through ``<distro>/distribution.yaml``
(the released packages). This script copies, from a checkout of the rosdistro
repository, only the entries that the keys of package.xml use, so that the test
(test/ros_package/test_package_xml.py) runs the real ``rosdep`` against them
without a network, and a key missing upstream fails it.

Usage: ``python scripts/pin_rosdep.py ROSDISTRO_CHECKOUT [--distro jazzy]``
"""

from __future__ import annotations

import argparse
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import yaml

REPO = Path(__file__).resolve().parents[1]
OUT = REPO / "test" / "data" / "rosdep"
DEPEND_TAGS = ("depend", "build_depend", "buildtool_depend", "exec_depend", "test_depend")


def package_keys(package_xml: Path) -> list[str]:
    root = ET.parse(package_xml).getroot()
    return sorted({e.text.strip() for tag in DEPEND_TAGS for e in root.iter(tag) if e.text})


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rosdistro", type=Path, help="checkout of the rosdistro repository")
    ap.add_argument("--distro", default="jazzy")
    args = ap.parse_args()
    keys = package_keys(REPO / "package.xml")
    commit = subprocess.run(
        ["git", "-C", str(args.rosdistro), "rev-parse", "HEAD"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    OUT.mkdir(parents=True, exist_ok=True)
    found: set[str] = set()
    for name in ("base.yaml", "python.yaml"):
        data = yaml.safe_load((args.rosdistro / "rosdep" / name).read_text())
        pinned = {k: data[k] for k in keys if k in data}
        found |= set(pinned)
        header = f"# rosdistro {commit} rosdep/{name}: the entries package.xml uses\n"
        (OUT / name).write_text(header + yaml.safe_dump(pinned, sort_keys=True))
    dist_path = args.rosdistro / args.distro / "distribution.yaml"
    dist: dict[str, Any] = yaml.safe_load(dist_path.read_text())
    repos = {}
    for repo_name, repo in dist["repositories"].items():
        released = (repo.get("release") or {}).get("packages") or [repo_name]
        if "release" in repo and any(k in released for k in keys):
            repos[repo_name] = {"release": repo["release"]}
            found |= {k for k in keys if k in released}
    pinned_dist = {
        "release_platforms": dist["release_platforms"],
        "repositories": repos,
        "type": dist["type"],
        "version": dist["version"],
    }
    (OUT / args.distro).mkdir(exist_ok=True)
    (OUT / args.distro / "distribution.yaml").write_text(
        f"# rosdistro {commit} {args.distro}/distribution.yaml: the repositories releasing "
        "the ROS packages package.xml uses\n" + yaml.safe_dump(pinned_dist, sort_keys=True)
    )
    index = {
        "distributions": {
            args.distro: {
                "distribution": [f"{args.distro}/distribution.yaml"],
                "distribution_status": "active",
                "distribution_type": "ros2",
                "python_version": 3,
            }
        },
        "type": "index",
        "version": 4,
    }
    (OUT / "index-v4.yaml").write_text(
        f"# pinned from rosdistro {commit}\n" + yaml.safe_dump(index)
    )
    missing = sorted(set(keys) - found)
    print(f"pinned {len(found)} of {len(keys)} keys from rosdistro {commit}")
    if missing:
        print(f"not in rosdistro (rosdep will fail on them): {', '.join(missing)}")
    return 1 if missing else 0


if __name__ == "__main__":
    raise SystemExit(main())
