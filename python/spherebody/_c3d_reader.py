"""The C3D reader's child process: ezc3d reads one file here, under memory and CPU limits,
and the arrays go back as an ``.npz``. Run as a script (``python _c3d_reader.py IN OUT
MEMORY_BYTES CPU_S``) so a crash inside ezc3d ends this process, not the caller's; it imports
nothing of spherebody. The parent (``spherebody.markers``) reads the exit status: 0 with the
file written, 3 with a one-line reason on stderr, anything else a crash."""

import resource
import sys


def main(source: str, target: str, memory: int, cpu_s: int) -> int:
    resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    resource.setrlimit(resource.RLIMIT_CPU, (cpu_s, cpu_s))
    import numpy as np

    try:
        import ezc3d

        c = ezc3d.c3d(source)
        point = c["parameters"]["POINT"]
        labels = list(point["LABELS"]["value"]) if "LABELS" in point else []
        if "LABELS2" in point:
            labels += list(point["LABELS2"]["value"])
        units = point["UNITS"]["value"] if "UNITS" in point else []
        rate = np.ravel(point["RATE"]["value"]) if "RATE" in point else np.array([c["header"]["points"]["frame_rate"]])
        arrays = {
            "points": np.ascontiguousarray(c["data"]["points"][:3]),
            "residuals": np.ascontiguousarray(c["data"]["meta_points"]["residuals"][0]),
            "labels": np.array([str(l) for l in labels], dtype=str),
            "units": np.array([str(u) for u in units][:1], dtype=str),
            "rate": np.asarray(rate, dtype=float)[:1],
            "first_frame": np.array([int(c["header"]["points"]["first_frame"])]),
        }
    except MemoryError:
        print(f"needs more than {memory >> 20} MiB to read", file=sys.stderr)
        return 3
    except Exception as e:  # ezc3d raises RuntimeError/IOError/IndexError with its own words
        print(str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__, file=sys.stderr)
        return 3
    with open(target, "wb") as f:
        np.savez(f, **arrays)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])))
