"""``blister phase-diagram``: beta(rho, T), the boundaries and the eq. 5 fit."""
import logging

import click

from blistercli.commands.options import figure_format, verbosity
from blistercli.physics.gel import CHI_MODELS
from blistercli.physics.skin import MATERIALS, MODULUS_LAWS

log = logging.getLogger("blistercli")


@click.command("phase-diagram")
@click.option("--out", type=click.Path(), default="runs/phase-diagram/phase-diagram.h5", show_default=True)
@click.option("--config", "config_path", type=click.Path(),
              help="YAML with grid, skin, gel and lattice sections.")
@click.option("--chi-model", type=click.Choice(list(CHI_MODELS)), help="gel.chi_model.")
@click.option("--modulus-law", type=click.Choice(MODULUS_LAWS), help="skin.modulus_law.")
@click.option("--material", type=click.Choice(MATERIALS), help="skin.material.")
@click.option("--extensibility", type=float, help="skin.extensibility: Gent's J_m.")
@click.option("--rho-points", type=int, help="grid.rho_points.")
@click.option("--T-points", "T_points", type=int, help="grid.T_points.")
@click.option("--calibration", "calibration_dir", type=click.Path(),
              help="A blister calibrate folder: the diagram of its fitted model (its skin, gel, site, lattice and specimen).")
@click.option("--plot", is_flag=True, help="Also write analogues of Figs. 5a and 6a-c (in --format).")
@figure_format
@click.option("--force", is_flag=True, help="Recompute even if the file matches its inputs; replace a file blistercli did not write.")
@verbosity
def command(out, config_path, chi_model, modulus_law, material, extensibility, rho_points, T_points, calibration_dir,
            plot, fmt, dpi, force):
    """beta(rho, T), the beta = 1 boundary and the eq. 5 coefficients."""
    from blistercli.config import phase as config
    from blistercli.config.schema import load_yaml
    from blistercli.workflows import phasediagram
    raw = load_yaml(config_path, "--config") if config_path else {}
    for section, key, value in (("gel", "chi_model", chi_model), ("skin", "modulus_law", modulus_law),
                                ("skin", "material", material), ("skin", "extensibility", extensibility),
                                ("grid", "rho_points", rho_points),
                                ("grid", "T_points", T_points)):
        if value is not None:
            raw.setdefault(section, {})
            if not isinstance(raw[section], dict):
                break                         # validation names the section
            raw[section][key] = value
    if calibration_dir:
        from blistercli.store.calibration import read_calibration
        from blistercli.workflows.calibration_applied import with_calibration
        spec = with_calibration(read_calibration(calibration_dir), raw, ("skin", "gel", "site", "lattice", "specimen"),
                                config.resolve)
    else:
        spec = config.resolve(raw)
    phasediagram.warn_conditions_outside(spec)
    if plot:
        from blistercli.viz import common
        common.plt()                          # a missing matplotlib is said before the work
    path, d = phasediagram.run(spec, out, force=force)
    if d is not None:
        b0, b1, b2 = d.coef
        log.info("beta = %.4g + %.4g/rho + %.4g T/rho (rms residual %.2g)", b0, b1, b2, d.rms)
        for T, one, lat in zip(d.boundary_T_K, d.rho_rel_gamma, d.rho_rel_lattice):
            log.info("boundary at %g K: rho_c = %.4g rho0 (one blister), %.4g rho0 (lattice)", T, one, lat)
    click.echo(str(path))
    if plot:
        from blistercli.store import curves
        from blistercli.store import phase as phase_file
        from blistercli.viz.common import FigureStyle
        from blistercli.viz.phase import phase_figures
        d = d or phase_file.read(path)
        for p in phase_figures(d, spec.model, curves.master_curve(spec.model.skin.curve_inputs()), path.with_suffix(""),
                               spec.conditions, style=FigureStyle(fmt, dpi)):
            click.echo(str(p))
