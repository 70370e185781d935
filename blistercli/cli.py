"""The ``blister`` command line: parse, call the library, write.

Every user error ends in one line on stderr naming the field and the fix, and
exit code 2; no traceback.
"""
import logging
import sys
from pathlib import Path

import click

from . import __version__
from .config import load_yaml
from .errors import BlisterError, ConvergenceError, InputError

log = logging.getLogger("blistercli")


def _configure_logging(verbose, quiet):
    level = logging.WARNING if quiet else (logging.DEBUG if verbose else logging.INFO)
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(message)s"))
    log.handlers[:] = [handler]
    log.setLevel(level)
    log.propagate = False


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="blister")
@click.option("-v", "--verbose", is_flag=True, help="More log output.")
@click.option("-q", "--quiet", is_flag=True, help="Only warnings and errors.")
@click.pass_context
def cli(ctx, verbose, quiet):
    """Blistering of thermo-sensitive hydrogels: tables, phase diagram, ensembles."""
    _configure_logging(verbose, quiet)
    ctx.obj = {"quiet": quiet}


def _float_list(ctx, param, value):
    return [float(v) for v in value] if value else []


@cli.command("pv-table")
@click.option("--out", "out", type=click.Path(), default="runs/pv-table/pv-table.h5",
              show_default=True, help="HDF5 file to write.")
@click.option("--config", "config_path", type=click.Path(), help="YAML with nodes, v_max and cases.")
@click.option("--R0-m", "R0_m", multiple=True, type=float, help="Defect radius [m] (repeatable).")
@click.option("--H-m", "H_m", multiple=True, type=float, help="Skin thickness [m] (repeatable).")
@click.option("--E-Pa", "E_Pa", multiple=True, type=float, help="Skin modulus [Pa] (repeatable).")
@click.option("--rho-rel", multiple=True, type=float, help="rho/rho0 for E = 3 rho R T (repeatable).")
@click.option("--T-K", "T_K", multiple=True, type=float, help="Temperature [K] (repeatable).")
@click.option("--G0", "G0", multiple=True, type=float, help="Adhesion energy [J/m^2] (repeatable).")
@click.option("--nodes", type=int, help="Chebyshev nodes of the skin solver.")
@click.option("--v-max", type=float, help="Largest tabulated V/R^3.")
@click.option("--force", is_flag=True, help="Rebuild even if the file matches its inputs.")
def pv_table(out, config_path, R0_m, H_m, E_Pa, rho_rel, T_K, G0, nodes, v_max, force):
    """Write the P-V master curve (and dimensional cases) to HDF5."""
    from itertools import product

    from .pvtable import resolve_table_inputs, write_table

    raw = load_yaml(config_path, "--config") if config_path else {}
    if nodes is not None:
        raw["nodes"] = nodes
    if v_max is not None:
        raw["v_max"] = v_max
    if R0_m or H_m or E_Pa or rho_rel or T_K or G0:
        from .constants import DEFECT_RADIUS, G0_PAPER, SKIN_THICKNESS
        moduli = [{"E_Pa": e} for e in E_Pa] or [
            {"rho_rel": r, "T_K": t} for r, t in product(rho_rel or [1.0], T_K or [320.0])]
        cases = [dict(R0_m=r, H_m=h, G0_J_per_m2=g, **m) for r, h, g, m in product(
            R0_m or [DEFECT_RADIUS], H_m or [SKIN_THICKNESS], G0 or [G0_PAPER], moduli)]
        raw["cases"] = list(raw.get("cases") or []) + cases
    inputs = resolve_table_inputs(raw)
    path, cached = write_table(out, inputs, force=force)
    click.echo(f"{path}{' (cached)' if cached else ''}")


@cli.command("phase-diagram")
@click.option("--out", type=click.Path(), default="runs/phase-diagram/phase-diagram.h5", show_default=True)
@click.option("--config", "config_path", type=click.Path(), help="YAML with ranges and model parameters.")
@click.option("--chi-model", type=click.Choice(["paper", "cai-suo"]))
@click.option("--rho-points", type=int)
@click.option("--T-points", "T_points", type=int)
@click.option("--calibrate", is_flag=True, help="Fit V_g and the skin modulus factor to the paper's observations.")
@click.option("--plot", is_flag=True, help="Also write PNG analogues of Figs. 5a and 6a-c.")
@click.option("--force", is_flag=True, help="Recompute even if the file matches its inputs.")
def phase_diagram(out, config_path, chi_model, rho_points, T_points, calibrate, plot, force):
    """beta(rho, T), the beta = 1 boundary and the eq. 5 coefficients."""
    from . import phasecmd

    raw = load_yaml(config_path, "--config") if config_path else {}
    for key, value in (("chi_model", chi_model), ("rho_points", rho_points), ("T_points", T_points)):
        if value is not None:
            raw[key] = value
    cfg = phasecmd.resolve(raw)
    path, params, summary = phasecmd.run(cfg, out, calibrate=calibrate, plot=plot, force=force)
    if summary:
        b0, b1, b2 = summary["beta"]
        log.info("beta = %.4g + %.4g/rho + %.4g T/rho (rms residual %.2g)", b0, b1, b2, summary["rms"])
        for T, r in summary["boundary"].items():
            log.info("boundary at %g K: rho_c = %.4g rho0 (one blister), %.4g rho0 (lattice)",
                     T, r, summary["lattice_boundary"][T])
    click.echo(str(path))


@cli.command("ensemble")
@click.argument("config_path", metavar="CONFIG.yaml", type=click.Path())
@click.option("--out", type=click.Path(), help="Output folder (default runs/<name>/).")
@click.option("--n-jobs", type=int, help="Parallel workers (overrides n_jobs in the config).")
@click.option("--force", is_flag=True, help="Replace results of a different config in the folder.")
@click.option("-q", "--quiet", is_flag=True, help="No progress bar, only warnings and errors.")
@click.option("--backend", type=click.Choice(["joblib", "dask"]), default="joblib", show_default=True,
              help="Local processes (joblib) or a Dask cluster.")
@click.option("--scheduler", help="Dask scheduler address (default: start a local cluster).")
@click.pass_context
def ensemble_cmd(ctx, config_path, out, n_jobs, force, quiet, backend, scheduler):
    """Run seeded lattice ensembles; write summary.csv and results.h5."""
    from .ensemble import load_config, run_ensemble

    if quiet:
        _configure_logging(False, True)
    quiet = quiet or ctx.obj["quiet"]
    from .ensemble import check_n_jobs
    cfg = load_config(config_path)
    if n_jobs is not None:
        check_n_jobs(n_jobs, "--n-jobs")
    folder = Path(out) if out else Path("runs") / cfg["name"]
    try:
        rows = run_ensemble(cfg, folder, n_jobs=n_jobs, force=force, progress=not quiet,
                            backend=backend, scheduler=scheduler)
    except KeyboardInterrupt:
        click.echo(f"interrupted: finished replicates are kept in {folder}/parts; "
                   f"run the same command again to resume", err=True)
        raise SystemExit(130)
    for row in rows:
        log.info("%s: n = %.4g +- %.2g /mm^2", row["case"], row["density_mean_per_mm2"],
                 row["density_std_per_mm2"])
    click.echo(str(folder / "summary.csv"))


@cli.command("plot")
@click.argument("run_path", metavar="RUN", type=click.Path())
@click.option("--out", help="Stem of the PNG files (default beside the input).")
def plot_cmd(run_path, out):
    """Standard figures of an output: an ensemble folder, a phase diagram or a P-V table."""
    from pathlib import Path as _P

    from .errors import InputError
    from .plots import plot_run
    if not _P(run_path).exists():
        raise InputError("RUN", f"{run_path} does not exist", "give an ensemble folder or an .h5 output")
    for p in plot_run(run_path, out):
        click.echo(str(p))


@cli.command("paper")
@click.option("--out", default="runs/paper", show_default=True, help="Output folder.")
@click.option("--quick", is_flag=True, help="Small lattices and few seeds (a smoke test).")
def paper_cmd(out, quick):
    """Reproduce the paper's figures and the side-by-side table of quoted numbers."""
    from .paper import make_paper
    for p in make_paper(out, quick=quick):
        click.echo(str(p))


def main(argv=None):
    """Console-script entry point: click in non-standalone mode, one-line errors."""
    try:
        cli.main(args=argv, prog_name="blister", standalone_mode=False)
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.exceptions.Abort:
        click.echo("interrupted", err=True)
        return 130
    except click.UsageError as exc:
        click.echo(f"error: {exc.format_message()} (see 'blister --help')", err=True)
        return 2
    except InputError as exc:
        click.echo(f"error: {exc}", err=True)
        return 2
    except ConvergenceError as exc:
        click.echo(f"error: numerical failure: {exc}", err=True)
        return 3
    except BlisterError as exc:
        click.echo(f"error: {exc}", err=True)
        return 2
    except OSError as exc:     # disk full, permission denied... while writing
        where = f" {exc.filename}" if getattr(exc, "filename", None) else ""
        click.echo(f"error: could not write{where}: {exc.strerror or exc}; earlier results "
                   "are left as they were (outputs are replaced only when complete)", err=True)
        return 1
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        return 130
    except SystemExit as exc:
        return exc.code
    return 0


def entry():
    sys.exit(main())
