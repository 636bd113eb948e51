#!/usr/bin/env python3
"""Print what skater_description.model makes of a URDF, one "key value" per line (for the C++
twin's gtest test_planar_model): bodies, k_ij pinned and free, or "error <message>"."""

import sys

from skater_description import model


def main(path: str) -> int:
    try:
        rig = model.load_rig(path)
    except model.ModelError as e:
        print(f"error {e}")
        return 0
    for label, b in (("arm1", rig.arm1), ("middle", rig.middle), ("arm2", rig.arm2)):
        print(f"{label}.mass {b.mass!r}")
        print(f"{label}.com_x {float(b.com[0])!r}")
        print(f"{label}.com_y {float(b.com[1])!r}")
        print(f"{label}.izz {b.izz!r}")
        print(f"{label}.pivot_x {float(b.pivot[0])!r}")
        print(f"{label}.pivot_y {float(b.pivot[1])!r}")
    print(f"free_joint.friction {rig.free_joint.friction!r}")
    print(f"free_joint.damping {rig.free_joint.damping!r}")
    for mode in model.MODES:
        k = model.inertia_coefficients(rig, mode)
        for name, v in k.as_dict().items():
            print(f"{mode}.{name} {float(v)!r}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
