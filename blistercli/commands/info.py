"""``blister info RUN`` and ``blister export RUN --csv``: what an output is, in a few lines;
its per-replicate results as a table."""
import csv
import io
from pathlib import Path

import click

from blistercli.commands.options import verbosity


def _made_line(h5_path):
    """When, with what and by which command an HDF5 output was made (its provenance)."""
    import json

    import h5py
    try:
        with h5py.File(h5_path, "r") as f:
            made = json.loads(f.attrs["provenance"])
            version = f.attrs.get("package_version", "?")
    except (OSError, KeyError, ValueError):
        return "made: not recorded (an output of an earlier version)"
    libs = ", ".join(f"{k} {v}" for k, v in made["versions"].items() if v)
    return (f"made: {made['made_utc']} by blistercli {version} ({libs}; Python {made['python']}), "
            f"command: {' '.join(made['command'][1:]) or '-'}")


def _ensemble_lines(folder):
    from blistercli.config.ensemble import resolve
    from blistercli.errors import InputError
    from blistercli.store import ensemble as ensemble_store
    from blistercli.workflows.ensemble.summary import describe_run
    results = ensemble_store.read_results(folder)
    try:
        described = describe_run(resolve(results.config))
    except InputError:
        described = "made by an earlier version"
    lines = [f"{folder}: an ensemble run '{results.config.get('name')}' (seed {results.config.get('seed')})",
             f"model: {described}",
             f"read: {results.config.get('read', {}).get('at', 'stall')} (density columns); "
             f"{len(results.cases)} case(s)"]
    lines.append(_made_line(Path(folder) / "results.h5"))
    if results.calibration:
        lines.append(f"calibration applied: {results.calibration['path']} (inputs {results.calibration['input_hash']})")
    for case in results.cases:
        row = case.summary
        band = (f", prediction {row['prediction_q50_per_mm2']:.4g} (16-84 %: {row['prediction_q16_per_mm2']:.4g}"
                f"-{row['prediction_q84_per_mm2']:.4g})" if row.get("prediction_q50_per_mm2") is not None else "")
        lines.append(f"  {case.label}: n = {row['density_mean_per_mm2']:.4g} +- {row['density_std_per_mm2']:.2g} /mm^2 "
                     f"over {row['replicates']} replicates{band}")
    return lines


def _file_lines(path):
    from blistercli.store.hdf5 import kind_of
    kind = kind_of(path)
    if kind == "pv-table":
        from blistercli.store import pvtable
        t = pvtable.read(path)
        lines = [f"{path}: a P-V table, {len(t.cases)} case(s)",
                 f"master curve: p_max = {t.master.p_max:.6g} at v = {t.master.v_at_max:.6g}"]
        return lines + [f"  rho {c.inputs.get('rho_rel', float('nan')):g} rho0, {c.inputs.get('T_K', float('nan')):g} K: "
                        f"E = {c.E_Pa:.4g} Pa, P_c = {c.P_c_Pa:.4g} Pa" for c in t.cases]
    if kind == "phase-diagram":
        from blistercli.store import phase
        d = phase.read(path)
        return [f"{path}: a phase diagram, {d.beta.shape[0]} x {d.beta.shape[1]} (rho x T)",
                "beta = %.4g + %.4g/rho + %.4g T/rho" % tuple(d.coef)] + \
               [f"  boundary at {T:g} K: rho_c = {a:.4g} rho0 (one blister), {b:.4g} rho0 (lattice)"
                for T, a, b in zip(d.boundary_T_K, d.rho_rel_gamma, d.rho_rel_lattice)]
    if kind == "calibration":
        from blistercli.store.calibration import read_calibration
        cal = read_calibration(path, "RUN")
        return [f"{path}: a calibration of {', '.join(cal.fit_keys)} to {len(cal.inputs['observations'])} "
                f"observation(s) at {len(cal.conditions)} condition(s), {len(cal.x)} evaluations",
                "fitted: " + ", ".join(f"{k} = {v:.4g}" for k, v in cal.fitted.items()),
                f"parameter samples for predictions: {len(cal.samples)}"]
    return [f"{path}: a blistercli {kind} file"]


def _target(run_path):
    from blistercli.errors import InputError
    path = Path(run_path)
    if not path.exists():
        raise InputError("RUN", f"{path} does not exist", "give an ensemble folder or an .h5 output")
    if path.is_dir() and (path / "calibration.h5").exists():
        return path / "calibration.h5"
    if path.is_dir() and not (path / "results.h5").exists():
        raise InputError("RUN", f"{path} holds no results.h5 or calibration.h5", "give a finished output")
    return path


@click.command("info")
@click.argument("run_path", metavar="RUN")
@verbosity
def info(run_path):
    """What an output is: its kind, model, inputs, key numbers and any calibration applied."""
    path = _target(run_path)
    for line in (_ensemble_lines(path) if path.is_dir() else _file_lines(path) + [_made_line(path)]):
        click.echo(line)


@click.command("export")
@click.argument("run_path", metavar="RUN")
@click.option("--csv", "as_csv", is_flag=True, required=True, help="Per-replicate results as CSV on stdout.")
@verbosity
def export(run_path, as_csv):
    """An ensemble's per-replicate results as CSV (one row per case and replicate)."""
    import numpy as np

    from blistercli.errors import InputError
    from blistercli.store import ensemble as ensemble_store
    path = _target(run_path)
    if not path.is_dir():
        raise InputError("RUN", f"{path} is not an ensemble folder", "export takes an ensemble run's folder")
    results = ensemble_store.read_results(path)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["case", "rho_rel", "T_K", "alpha", "replicate", "inflated", "density_per_mm2",
                     "mean_inflated_volume_mm3", "largest_volume_mm3"])
    for case in results.cases:
        for r, rep in enumerate(case.replicates):
            inflated = np.asarray(rep.inflated, bool)
            n = int(inflated.sum())
            vol = rep.volume_m3 * 1e9
            writer.writerow([case.label, case.rho_rel, case.T_K, case.alpha, r, n, n / results.area_mm2,
                             float(vol[inflated].mean()) if n else 0.0, float(vol.max())])
    click.echo(buffer.getvalue(), nl=False)
