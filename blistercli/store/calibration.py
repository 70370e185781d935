"""A calibration's folder: the evaluations kept as they finish (the resume) and the
trace ``calibration.h5``; the one owner of both formats."""
import hashlib
import json
from pathlib import Path

import numpy as np

from blistercli.store import hdf5
from blistercli.store.atomic import atomic_path
from blistercli.store.stamps import KEYS, mismatch, stamp


class Evaluations:
    """Evaluations on disk (one small file each, written atomically, stamped with the
    fit's inputs): the resume."""

    def __init__(self, folder, inputs_hash):
        self.folder = Path(folder) / "evaluations"
        self.folder.mkdir(parents=True, exist_ok=True)
        self.hash = inputs_hash

    def _path(self, x):
        key = hashlib.sha256((self.hash + json.dumps([float(f"{v:.12g}") for v in x])).encode()).hexdigest()[:16]
        return self.folder / f"{key}.npz"

    def get(self, x):
        path = self._path(x)
        try:
            with np.load(path) as z:
                if mismatch({k: z[k] for k in KEYS if k in z.files}, "evaluation", input_hash=self.hash) is None:
                    n = int(z["conditions"])
                    return [tuple(z[f"{k}_{c}"] for k in ("dens", "late", "margin")) for c in range(n)]
        except Exception:                 # missing, damaged or another version's: evaluate again
            pass
        return None

    def put(self, x, values):
        arrays = {f"{k}_{c}": v for c, vals in enumerate(values) for k, v in zip(("dens", "late", "margin"), vals)}
        with atomic_path(self._path(x)) as tmp:
            with open(tmp, "wb") as fh:
                np.savez(fh, **stamp("evaluation", input_hash=self.hash), conditions=len(values),
                         x=np.asarray(x, float), **arrays)


def write_trace(path, inputs, result):
    keys = list(result["fit"])
    with hdf5.atomic_h5(path, inputs, "calibration") as f:
        trace = result["trace"]
        hdf5.add_dataset(f, "x", np.array([t[0] for t in trace]).reshape(len(trace), len(keys)), "config units",
                         "parameter values evaluated, columns in the order of attribute fit_keys")
        hdf5.add_dataset(f, "objective", [t[1] for t in trace], "1", "objective at each evaluation")
        hdf5.add_dataset(f, "terms", np.array([t[2] for t in trace]), "1",
                         "each observation's term, then each trend's, at each evaluation, in the file's order")
        hdf5.add_dataset(f, "worst_margin", [t[3] for t in trace], "1",
                         "worst yes/no margin (log gamma_L, signed) at each evaluation")
        dens = np.array([[v[0].mean() for v in t[4]] for t in trace])
        hdf5.add_dataset(f, "density_mean_per_mm2", dens, "1/mm^2",
                         "model density at each condition (attribute conditions) at each evaluation")
        f.attrs["fit_keys"] = json.dumps(keys)
        f.attrs["conditions"] = json.dumps(result["conditions"])
        f.attrs["fitted"] = json.dumps(result["fit"])
        f.attrs["best_objective"] = result["objective"]
        f.attrs["seconds"] = result["seconds"]
