"""``blister pv-table``: the master P-V curve and dimensional cases, into HDF5."""
import click

from blistercli.commands.options import verbosity
from blistercli.physics.skin import MATERIALS, MODULUS_LAWS


def _option_of(field):
    """The option a case's key came from (cases[3].skin.R0_m -> --R0-m); None if none did."""
    import re
    m = re.fullmatch(r"cases\[\d+\]\.(?:skin\.)?(\w+)", field)
    if not m:
        return None
    return {"rho_rel": "--rho-rel", "T_K": "--T-K", "R0_m": "--R0-m", "H_m": "--H-m", "G0_J_per_m2": "--G0-J-per-m2",
            "modulus_factor": "--modulus-factor", "E_Pa": "--E-Pa", "modulus_law": "--modulus-law"}.get(m.group(1))


def _many(name, help, *aliases):
    return click.option(name, *aliases, multiple=True, type=float, help=help + " (repeatable)")


@click.command("pv-table")
@click.option("--out", default="runs/pv-table/pv-table.h5", show_default=True, type=click.Path(),
              help="HDF5 file to write.")
@click.option("--config", "config_path", type=click.Path(),
              help="YAML with nodes, v_min, v_max, points_per_decade, skin and cases.")
@_many("--rho-rel", "rho_rel = rho/rho0 of a case; default 1", "rho_rel")
@_many("--T-K", "Temperature [K] of a case; default 320", "T_K")
@_many("--R0-m", "skin.R0_m: defect radius [m]", "R0_m")
@_many("--H-m", "skin.H_m: skin thickness [m]", "H_m")
@_many("--G0-J-per-m2", "skin.G0_J_per_m2: adhesion energy [J/m^2]; inf: none", "G0_J_per_m2", "--G0")
@_many("--modulus-factor", "skin.modulus_factor: E = factor x 3 rho R T", "modulus_factor")
@_many("--E-Pa", "skin.E_Pa: a fixed Young's modulus [Pa]", "E_Pa")
@click.option("--modulus-law", "modulus_law", multiple=True, type=click.Choice(MODULUS_LAWS),
              help="skin.modulus_law: constant (the paper's) or collapse (repeatable)")
@click.option("--material", type=click.Choice(MATERIALS),
              help="skin.material: the strain energy of every case's skin (one curve per table)")
@click.option("--extensibility", type=float, help="skin.extensibility: Gent's J_m (gent only)")
@click.option("--calibration", "calibration_dir", type=click.Path(),
              help="A blister calibrate folder: the curves of its fitted skin and gel.")
@click.option("--nodes", type=int, help="Chebyshev nodes of the skin solver.")
@click.option("--v-max", type=float, help="Largest tabulated V/R^3.")
@click.option("--force", is_flag=True, help="Rebuild even if the file matches its inputs; replace a file blistercli did not write.")
@verbosity
def command(out, config_path, rho_rel, T_K, R0_m, H_m, G0_J_per_m2, modulus_factor, E_Pa, modulus_law,
            material, extensibility, calibration_dir, nodes, v_max, force):
    """Write the P-V master curve and dimensional cases to HDF5.

    Repeated options form the cartesian product of cases; skin values not given
    are the shared defaults (docs/glossary.md), as in every other command.
    """
    from blistercli.config import pvtable as config
    from blistercli.config.schema import load_yaml
    from blistercli.errors import InputError
    from blistercli.workflows.pvtable import write_table
    raw = load_yaml(config_path, "--config") if config_path else {}
    typed = not raw.get("cases")                  # every case is then made from the options
    for key, value in (("nodes", nodes), ("v_max", v_max)):
        if value is not None:
            raw[key] = value
    for key, value in (("material", material), ("extensibility", extensibility)):
        if value is not None:
            raw.setdefault("skin", {})
            if isinstance(raw["skin"], dict):     # else validation names the section
                raw["skin"][key] = value
    skin = dict(R0_m=R0_m, H_m=H_m, G0_J_per_m2=G0_J_per_m2, modulus_factor=modulus_factor, E_Pa=E_Pa,
                modulus_law=modulus_law)
    if rho_rel or T_K or any(skin.values()):
        raw["cases"] = list(raw.get("cases") or []) + config.cases_from_options(rho_rel, T_K, **skin)
    if calibration_dir:
        from blistercli.store.calibration import read_calibration
        from blistercli.workflows.calibration_applied import with_calibration
        spec = with_calibration(read_calibration(calibration_dir), raw, ("skin", "gel"), config.resolve)
    else:
        try:
            spec = config.resolve(raw)
        except InputError as exc:                 # a case made from the options: name the option typed
            option = _option_of(exc.field) if typed else None
            if option is None:
                raise
            raise InputError(option, exc.problem, exc.fix) from None
    path, cached = write_table(out, spec, force=force)
    click.echo(f"{path}{' (cached)' if cached else ''}")
