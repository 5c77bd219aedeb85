"""Reading a pmfrag run file (HDF5 format "pmfrag-run", doc/output.md) with h5py: the
lattice, the frames on demand, the break events and the series, as numpy arrays (SI)."""
import h5py
import numpy as np

from .errors import ReportError


def _text(ds):
    v = ds[()]
    return v.decode("utf-8", "replace") if isinstance(v, bytes) else str(v)


def _names(ds):
    return [v.decode("utf-8", "replace") if isinstance(v, bytes) else str(v) for v in ds[()]]


def is_run_file(path):
    """True for an HDF5 file whose /meta says format "pmfrag-run" (not checkpoints)."""
    try:
        with h5py.File(path, "r") as f:
            fmt = f["meta"].attrs.get("format", b"")
            fmt = fmt.decode() if isinstance(fmt, bytes) else str(fmt)
            return fmt == "pmfrag-run"
    except (OSError, KeyError):
        return False


class RunFile:
    """One run file, opened read-only for the lifetime of the object."""

    def __init__(self, path):
        self.path = path
        try:
            self.f = h5py.File(path, "r")
        except OSError as e:
            raise ReportError(f"cannot open run file {path}: {e}") from None
        try:
            f = self.f
            lat = f["lattice"]
            self.dim = int(lat.attrs["dim"])
            self.r0 = float(lat.attrs["r0"])
            self.dt = float(lat.attrs["dt"])
            self.x0 = lat["positions"][...]
            self.n = self.x0.shape[0]
            self.phase = lat["phase"][...]
            self.phase_names = _names(lat["phase_names"])
            self.bonds = lat["bonds"][...] if "bonds" in lat else np.zeros((0, 3), np.uint32)
            bc = lat["bond_classes"] if "bond_classes" in lat else None
            get = (lambda k: bc[k][...].astype(float) if bc is not None and k in bc
                   else np.zeros(0))
            self.bond_G, self.bond_H = get("G"), get("H")
            self.bond_p, self.bond_q, self.bond_break = get("p"), get("q"), get("break_length")
            meta = f["meta"]
            self.case_toml = _text(meta["case_toml"]) if "case_toml" in meta else ""
            self.case_path = _text(meta["case_path"]) if "case_path" in meta else ""
            self.build_info = _text(meta["build_info"]) if "build_info" in meta else ""
            self.version = _text(meta["pmfrag_version"]) if "pmfrag_version" in meta else ""
            self.created = _text(meta["created"]) if "created" in meta else ""
            self.frame_names = sorted(f["frames"]) if "frames" in f else []
            self.frame_times = np.array([float(f["frames"][k].attrs["time"])
                                         for k in self.frame_names])
            self.series = {}
            if "series" in f and "values" in f["series"]:
                cols = _names(f["series/columns"])
                vals = f["series/values"][...]
                self.series = {c: vals[:, k] for k, c in enumerate(cols)}
            b = f["breaks"] if "breaks" in f else None
            self.break_times = b["time"][...] if b is not None and "time" in b else np.zeros(0)
        except (KeyError, ValueError, TypeError) as e:
            self.f.close()
            raise ReportError(f"{path}: not a readable pmfrag run file ({e})") from None

    def close(self):
        self.f.close()

    def frame(self, k):
        """Frame k: dict with time, step, positions, velocities, forces (if stored), damage,
        intact_bonds ((k, 2) or None for version-1 files)."""
        g = self.f["frames"][self.frame_names[k]]
        out = {"time": float(g.attrs["time"]), "step": int(g.attrs["step"]),
               "name": self.frame_names[k]}
        for key in ("positions", "velocities", "forces", "damage", "intact_bonds"):
            out[key] = g[key][...] if key in g else None
        return out

    def max_force(self):
        """The largest particle force magnitude of any frame [N] (0 without forces)."""
        top = 0.0
        for name in self.frame_names:
            g = self.f["frames"][name]
            if "forces" in g:
                f = g["forces"][...]
                if len(f):
                    top = max(top, float(np.sqrt((f * f).sum(axis=1)).max()))
        return top

    def frame_at(self, t):
        """Index of the last frame at or before t (+ half a step), else the first frame."""
        if t is None or len(self.frame_times) == 0:
            return len(self.frame_names) - 1
        ok = np.nonzero(self.frame_times <= t + 0.5 * self.dt)[0]
        return int(ok[-1]) if len(ok) else 0
